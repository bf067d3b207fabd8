# SPDX-License-Identifier: GPL-3.0-or-later
conflux_executable(meshfreeFoam SOURCES main.cpp LIBS flow)
