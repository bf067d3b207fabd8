# SPDX-License-Identifier: GPL-3.0-or-later
conflux_executable(decomposeCloud SOURCES main.cpp LIBS parallel)
