# Chapter-5 design of experiments: designs (fractional, CCD, LHS, D-optimal),
# the §5.2 protocol per point, response surfaces, effects, steepest descent.
snowride_sublibrary(sim-doe LIBS snowride-sim-model snowride-spectral sr::gsl Threads::Threads m)
