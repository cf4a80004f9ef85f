"""The simulator: worlds, robots, sensors, networks and the runs that put them together.

Plain Python around the compiled kernels (`huntgather.kernels`): configuration becomes arrays
here, and episodes come back as `Episode` objects.
"""
