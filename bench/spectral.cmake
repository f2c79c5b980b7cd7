# Welch PSD against scipy.signal.welch (issue 4 target: >= 3x faster on 10^7
# samples, N = 2048, 75 % overlap), both timed in the same run on the same data.
add_executable(bench_spectral_welch ${CMAKE_CURRENT_SOURCE_DIR}/spectral_welch.c)
target_link_libraries(bench_spectral_welch PRIVATE snowride-spectral)
target_compile_definitions(bench_spectral_welch PRIVATE
  SR_BENCH_SCIPY_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/spectral_welch_scipy.py")

# Bias and 95 % coverage of the roughness fit on short segments (issue 16).
add_executable(bench_spectral_fit_bias ${CMAKE_CURRENT_SOURCE_DIR}/spectral_fit_bias.c)
target_link_libraries(bench_spectral_fit_bias PRIVATE snowride-spectral)

# The PSD of a 10^7-sample run-store channel as whole processes against
# soundfile + scipy.signal.welch, and sr_welch_psd against FFTW alone (issue 16).
add_executable(bench_spectral_process ${CMAKE_CURRENT_SOURCE_DIR}/spectral_process.c)
target_link_libraries(bench_spectral_process PRIVATE snowride-spectral sr::fftw3)
target_compile_definitions(bench_spectral_process PRIVATE
  SR_BENCH_SPECTRAL="$<TARGET_FILE:prog-spectral>"
  SR_BENCH_PEER="${CMAKE_CURRENT_SOURCE_DIR}/spectral_process_peer.py")
add_dependencies(bench_spectral_process prog-spectral)
