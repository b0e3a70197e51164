"""The crowd simulator, its gymnasium environment and the scenario suites.

:func:`register_gymnasium_envs` registers ``SocialNav-v0`` with gymnasium without importing the simulator
(the environment's module is imported by ``gymnasium.make``).  It is the package's ``gymnasium.envs`` entry
point, which gymnasium releases before 1.0 call when gymnasium is imported; gymnasium 1.x no longer loads
entry points, so there ``gymnasium.make("envs.crowd_env:SocialNav-v0")`` (which imports the module that
registers the id) or an ``import envs.crowd_env`` first is needed.
"""

SOCIAL_NAV_ID = "SocialNav-v0"


def register_gymnasium_envs() -> None:
    """Register ``SocialNav-v0`` (entry point ``envs.crowd_env:CrowdNavEnv``) with gymnasium; idempotent."""
    # the registration module itself, not the package: an entry point runs while gymnasium is still importing
    from gymnasium.envs.registration import register, registry

    if SOCIAL_NAV_ID not in registry:
        register(id=SOCIAL_NAV_ID, entry_point="envs.crowd_env:CrowdNavEnv")
