"""Force laws written once as compiled plain-float functions over plain arrays.

Every law of the plough model that runs inside the time integration (point contacts with
regularised Coulomb friction, the skid shoes' pitch stops, the share soil laws, the seabed
height fields, the towline laws and the depth tables) is a numba ``@njit(cache=True)``
function here, taking floats and float arrays and returning floats or tuples of floats.
The model classes (:mod:`ploughsim.model`, :mod:`ploughsim.soil`, :mod:`ploughsim.terrain`)
call these functions, so the steady solver, the Exudyn user functions and the recorder use
one implementation of each law. The physics, equations and references are documented on
the model classes that wrap them; each function here names the class it serves.

Compiled code is cached on disk beside the modules (``__pycache__``), so only the first
run after an install pays the compilation (a few seconds).
"""
