"""Environments: the built-in traffic grid (``mairl.envs.traffic``) and, with the
``sumo`` extra, SUMO networks (``mairl.envs.sumo``)."""
