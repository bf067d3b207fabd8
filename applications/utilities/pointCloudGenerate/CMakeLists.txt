# SPDX-License-Identifier: GPL-3.0-or-later
conflux_executable(pointCloudGenerate SOURCES main.cpp LIBS cloud)
