# SoGuDiff for deployment: the paper's planner (sogudiff.yaml) with two optional safety extensions that
# are not in the paper's rule: the escape fallback (planners/sogudiff/projection/escape.py: after a rejected
# projection, where standing would come within the clearance of a predicted obstacle, project 8 escape
# references and follow the one that keeps farthest away) and a stricter acceptance (a projected plan may
# come at most 0.05 m inside the 0.65 m clearance instead of the paper's 0.1 m, i.e. at least 0.10 m from
# contact at our radii). Measured on the whole geometric suite in the README ("Stricter acceptance").
defaults:
  - sogudiff
  - _self_
escape_headings: 8
projection:
  max_penetration: 0.05
