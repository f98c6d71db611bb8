"""The ten-line helirig controller of the README: the LQI law of `helirig design --controller
lqi --json` (its file is the one argument), without anti-windup or bumpless start."""
import json
import numpy as np
from helirig import Controller

class Lqi(Controller):
    measures = "true_state"                                  # step gets Truth.x (13 states)
    def __init__(self, args):
        super().__init__(args)
        c = json.load(open(args[0]))["controller"]
        self.ac, self.bc, self.cc, self.dc = (np.array(c[k]) for k in ("ac", "bc", "cc", "dc"))
        self.z = np.zeros(len(self.ac))                       # the 3 tracking integrators
    def step(self, tick, x):
        e = np.concatenate([tick.reference_body_ftps, x])      # e = [r; x]
        u, self.z = self.cc @ self.z + self.dc @ e, self.ac @ self.z + self.bc @ e
        return u                                              # lat, lon, ped, col (rad)

if __name__ == "__main__":
    Lqi.main()
