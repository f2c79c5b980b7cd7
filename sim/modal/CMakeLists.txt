# Chapter-4 analyses of the model: static loads (Tables 4.1-4.2), modes
# (eq. 4.1, Tables 4.6-4.7), impulse FRFs (§4.3.3), sine transmissibility
# (§4.3.4, eq. 4.3).
snowride_sublibrary(sim-modal LIBS snowride-sim-model snowride-spectral sr::gsl m)
