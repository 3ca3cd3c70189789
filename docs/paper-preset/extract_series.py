#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
# Extracts the small series of the paper-preset run into docs/paper-preset/series.csv.
import csv, sys, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
cols = {'time_s': f['time'][:], 'step': f['step'][:],
        'balance_error': f['energy/balance_error'][:], 'kinetic_J_per_m': f['energy/kinetic'][:],
        'total_J_per_m': f['energy/total'][:], 'friction_J_per_m': f['energy/friction'][:],
        'mu_lower': f['interface/lower/mu'][:], 'mu_upper': f['interface/upper/mu'][:],
        'lower_fy_N_per_m': f['interface/lower/fy'][:], 'thickness_m': f['fault/thickness'][:],
        'pairs': f['contact/pairs'][:], 'detections': f['contact/detections'][:]}
with open(sys.argv[2], 'w', newline='') as out:
    w = csv.writer(out)
    w.writerow(cols)
    for i in range(len(cols['time_s'])):
        w.writerow([f"{cols[k][i]:.9g}" for k in cols])
b = cols['balance_error']
print('rows', len(b), 'worst |balance|', np.nanmax(np.abs(b)), 'nan', bool(np.isnan(b).any()),
      't_end', cols['time_s'][-1])
