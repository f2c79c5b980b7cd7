#!/bin/sh
# cli_highpass_scipy.sh — `psd --highpass F --highpass-convention scipy`
# equals scipy.signal.welch of scipy.signal.filtfilt(*butter(K, F, 'high',
# fs=fs), x) (issue 16), computed here by scipy itself (the independent
# peer), for K = 2 and 4; and the default convention (the pair -3 dB at F)
# is not that filter. Skips (exit 0, message) without python3 + scipy.
set -eu
B=snowride-spectral
PY=/usr/bin/python3
[ -x "$PY" ] && "$PY" -c 'import scipy.signal' 2> /dev/null || { echo "SKIP: no python3 with scipy"; exit 0; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T"
$B synth --law mean --length 400 --seed 11 -o p.csv -q
for K in 2 4; do
  $B psd --profile p.csv -N 2048 --highpass 0.05 --highpass-order $K --highpass-convention scipy -o s$K.csv -q
  $B psd --profile p.csv -N 2048 --highpass 0.05 --highpass-order $K -o d$K.csv -q
  "$PY" - "$K" <<'PYEOF'
import sys, numpy as np, scipy.signal as sg
K = int(sys.argv[1])
rows = [l.split(",") for l in open("p.csv") if l[0] not in "#x"]
x = np.array([float(r[0]) for r in rows]); z = np.array([float(r[1]) for r in rows])
fs = (len(x) - 1) / (x[-1] - x[0])
b, a = sg.butter(K, 0.05, "high", fs=fs)
y = sg.filtfilt(b, a, z) if K == 2 else sg.sosfiltfilt(sg.butter(K, 0.05, "high", fs=fs, output="sos"), z)
f, P = sg.welch(y, fs=fs, window="hann", nperseg=2048, noverlap=1536)
def load(p):
    r = [l.split(",") for l in open(p) if l[0] not in "#f"]
    return np.array([float(v[1]) for v in r])
S = load("s%d.csv" % K); D = load("d%d.csv" % K)
m = P > 1e-30 * P.max()
rel = np.max(np.abs(S[m] - P[m]) / P[m])
low = np.max(D[1:8] / S[1:8])
print("K=%d: scipy convention vs scipy: max rel diff %.2e; default/scipy at the lowest bins up to %.2f" % (K, rel, low))
sys.exit(0 if rel < 1e-8 and low > 1.05 else 1)
PYEOF
done
echo "PASS: --highpass-convention scipy = scipy filtfilt(butter)"
