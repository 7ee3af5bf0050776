"""Pictures of what undergrowth sees: PNG figures (matplotlib, ``viz.figures``) and live
recordings behind one protocol (``viz.visualizer``): null, Rerun ``.rrd`` and ROS 2 MCAP."""
