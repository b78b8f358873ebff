"""Vehicle models: the compiled right-hand sides of the 14-DOF, 7-DOF horizontal and 7-DOF
linear vertical plants, their shared corner and planar equations, the model dispatch and the static
equilibrium."""


