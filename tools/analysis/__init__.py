# SPDX-License-Identifier: GPL-3.0-or-later
"""Analysis of gouge fault runs (the paper's figures), with Debian's numpy, h5py, matplotlib."""
