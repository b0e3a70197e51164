"""SoGuDiff: a style-guided diffusion planner for socially aware navigation.

The planner (:mod:`~planners.sogudiff.planner`) conditions on the scene and a style
(:mod:`~planners.sogudiff.conditioning`), samples candidate plans with classifier-free guidance
(:mod:`~planners.sogudiff.runtime`, the network in :mod:`~planners.sogudiff.model`), picks one
(:mod:`~planners.sogudiff.selector`) and makes it feasible (:mod:`~planners.sogudiff.projection`).
The network learns from the demonstrations of a sampling expert (:mod:`~planners.sogudiff.expert`,
:mod:`~planners.sogudiff.data`) in :mod:`~planners.sogudiff.train`.
"""
