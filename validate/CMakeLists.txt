# snowride-validate: simulated-vs-measured metrics and the HTML report
# (docs/validate.md). The library needs only the spectral stage (Welch PSD,
# peaks).
snowride_stage(validate LIBS snowride-spectral sr::gsl m)
