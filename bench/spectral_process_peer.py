"""spectral_process_peer.py — the peer of bench/spectral_process.c: what a
Python user runs for the same PSD as `snowride-spectral psd`: read the run
store's WAV with soundfile, scipy.signal.welch (N 2048, 75 %, Hann, constant
detrend, mean), write freq,psd as CSV. Usage: spectral_process_peer.py WAV OUT.csv"""
import sys

import numpy as np
import scipy.signal
import soundfile

x, fs = soundfile.read(sys.argv[1], dtype="float64")
f, p = scipy.signal.welch(x, fs=fs, window="hann", nperseg=2048, noverlap=1536,
                          detrend="constant", average="mean")
np.savetxt(sys.argv[2], np.column_stack([f, p]), delimiter=",", fmt="%.12g",
           header="freq,psd", comments="")
