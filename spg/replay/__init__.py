"""3-D replays of a simulated build: a rerun recording (.rrd) a user opens and rotates in the rerun viewer.

`ReplayRecorder` (spg.replay.recorder) is a step hook of a TabletopEnv: after every simulated step
it logs the blocks (as boxes) and the other bodies (the table, the robot arm's links as their
meshes) that moved. The rerun SDK is an optional extra: `pip install 'spg[replay]'`.
"""
