"""The Hydra configs of the benchmark and the training apps, shipped as package data.

The apps name them as ``config_path="pkg://conf"``, so they are found both in a source checkout and in an
installed wheel; the YAML files under this folder are the configs themselves.
"""
