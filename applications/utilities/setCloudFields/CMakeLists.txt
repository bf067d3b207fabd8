# SPDX-License-Identifier: GPL-3.0-or-later
conflux_executable(setCloudFields SOURCES main.cpp LIBS cloud)
