# Spectral tests (issue 4). Reference values: gen_welch_ref.py -> welch_ref.txt
# (regenerate with /usr/bin/python3 gen_welch_ref.py > welch_ref.txt).
snowride_unit_test(spectral_welch test_welch.c LIBS snowride-spectral)
snowride_unit_test(spectral_welch_scipy test_welch_scipy.c LIBS snowride-spectral)
snowride_unit_test(spectral_welch_batch test_welch_batch.c LIBS snowride-spectral)
snowride_unit_test(spectral_fit test_fit.c LIBS snowride-spectral)
snowride_unit_test(spectral_fit_short test_fit_short.c LIBS snowride-spectral)
snowride_unit_test(spectral_iri test_iri.c LIBS snowride-spectral)
snowride_unit_test(spectral_comfort test_comfort.c LIBS snowride-spectral)
snowride_unit_test(spectral_frf_peaks test_frf_peaks.c LIBS snowride-spectral)
snowride_unit_test(spectral_spectrum_io test_spectrum_io.c LIBS snowride-spectral)
snowride_cli_test(spectral_pipeline COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_pipeline.sh)
snowride_cli_test(spectral_bad_input COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh)
snowride_fuzz_target(spectrum_csv fuzz_spectrum_csv.c
  CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_spectrum_csv LIBS snowride-spectral)
snowride_cli_test(spectral_highpass_scipy COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_highpass_scipy.sh)
snowride_cli_test(spectral_roughness COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_roughness.sh)
