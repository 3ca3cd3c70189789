// SPDX-License-Identifier: GPL-3.0-or-later
// The one doctest executable: every test file under tests/ links into it.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
