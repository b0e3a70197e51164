# A planner from any installed package:  planner=custom planner._target_=my_pkg.MyPlanner [+planner.arg=...]
_target_: ???
