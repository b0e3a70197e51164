"""The constants of the SoGuDiff expert objective (the paper's values): the robot limits, Hall's proxemic
distances and their ladder ratios, the encounter gates, the term weights, the look-ahead of the social window
and the map clearances."""

from __future__ import annotations

import math

from envs.types import RobotLimits
from planners.sogudiff.conditioning import HORIZON
from planners.sogudiff.conditioning import PLAN_DT as DT

V_MAX = RobotLimits.v_max  #: [m/s]
A_MAX = RobotLimits.accel_max  #: [m/s^2]
W_MAX = RobotLimits.omega_max  #: [rad/s]
ALPHA_MAX = RobotLimits.alpha_max  #: [rad/s^2]
R_ROBOT = 0.25
R_HUMAN = 0.25
R_C = 0.50  #: contact distance R_robot + R_human [m]
D_INT = 0.46  #: Hall intimate distance [m]
D_PER = 1.22  #: Hall personal distance [m]
D_SOC = 3.66  #: Hall social distance [m]
RHO_DN = D_PER / R_C  #: 2.44
RHO_UP = D_SOC / D_PER  #: 3.00
V_WALK = 1.34  #: Weidmann free-flow walking speed v-bar [m/s]
COS_PSI = math.sqrt(2.0) / 2.0  #: 45 deg encounter cone
DV_MAX = V_WALK / 2.0  #: 0.67 m/s co-motion gate
V_MIN = 0.05  #: below this a pedestrian is stationary [m/s]
LAMBDA_SMOOTH = 0.05
W_SOCIAL = 4.0
T_LOOK = D_SOC / V_WALK  #: 2.73 s
K_TAIL = int(round((T_LOOK - HORIZON * DT) / DT))  #: 23 coasting steps
W_ZONE = D_PER - R_C  #: 0.72 m minimum zone width
PROG_MAX = V_MAX * DT * HORIZON * (HORIZON + 1) / 2.0  #: 26.4
JERK_MAX = 2.0 * A_MAX / DT  #: 60 m/s^3
AJERK_MAX = 2.0 * ALPHA_MAX / DT  #: ~125.7 rad/s^3
MAP_CLEARANCE = 0.25  #: minimum clearance to occupied cells (hard constraint and FMM blocking) [m]
PED_BLOCK_RADIUS = 0.5  #: pedestrian space-time footprint radius in the goal field [m]
D_SAFE = R_C  #: hard pedestrian clearance [m]

SOCIAL_TERMS = ("prox", "rear", "side", "ttc", "cut", "group")
