"""helirig in Python: write a controller for the helirig R-50 rig as one `step` method.

    from helirig import Controller

    class Hold(Controller):
        measures = "true_state"
        def step(self, tick, x):
            return [0.0, 0.0, 0.0, 0.0]

    if __name__ == "__main__":
        Hold.main()

`samples` mirrors the Rust wire samples with ctypes, `wire` opens a run's services,
`logic` pairs ticks with measurements, `controller` runs the loop (see README, "A controller
in Python").
"""

from .controller import Controller
from .logic import LIMIT_RAD, TickInfo
from .samples import WIRE_VERSION

__all__ = ["Controller", "LIMIT_RAD", "TickInfo", "WIRE_VERSION"]
