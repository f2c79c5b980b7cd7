# The 9-DOF ride model (seed chapter 3, MODEL.md): vehicle file, kinematics,
# forces, track, equilibrium, time-domain runs. The vehicle files in
# vehicles/ are data: copied to <build>/share/snowride/vehicles and installed
# to <prefix>/share/snowride/vehicles, where the programs find them relative
# to their own location (core/datapath.c).
snowride_sublibrary(sim-model LIBS snowride-spectral sr::gsl Threads::Threads m)
snowride_data_files(vehicles ${CMAKE_CURRENT_SOURCE_DIR}/vehicles/mxz800-2004.json)
