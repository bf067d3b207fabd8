# SPDX-License-Identifier: GPL-3.0-or-later
conflux_executable(reconstructCloud SOURCES main.cpp LIBS parallel)
