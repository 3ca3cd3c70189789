# SPDX-License-Identifier: GPL-3.0-or-later
"""gouge tools (scripts and the Python analysis package)."""
