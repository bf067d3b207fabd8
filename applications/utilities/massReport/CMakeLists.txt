# SPDX-License-Identifier: GPL-3.0-or-later
conflux_executable(massReport SOURCES main.cpp LIBS masses parallel)
