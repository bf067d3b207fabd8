# SPDX-License-Identifier: GPL-3.0-or-later
conflux_executable(volumeCheck SOURCES main.cpp ExpectedVolume.cpp RestLevel.cpp LIBS flow parallel)
