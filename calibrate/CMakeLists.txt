# snowride-calibrate: vehicle parameters fitted to a test day's field runs
# (docs/calibrate.md). Uses the model (sim) and validate's metrics; the model
# never knows about it.
find_package(Threads REQUIRED)
snowride_stage(calibrate LIBS snowride-sim-model snowride-validate sr::gsl Threads::Threads m)
