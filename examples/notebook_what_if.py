"""What-if budgeting from Python, as in a notebook: sweep the gyro-bias one-sigma and watch the
gyrocompass azimuth error of orientation case 1 (latitude 45 deg) grow as the root sum of squares
of the bias term, bias / (Omega cos(latitude)), and everything else. With matplotlib installed it
also draws the sweep (what_if.png); --no-plot only prints.

    PYTHONPATH=build/python python3 examples/notebook_what_if.py
"""
import math
import sys

import isu

biases_deg_h = [0.003, 0.01, 0.03, 0.1, 0.3, 1.0]
east_arcsec = []
print(f"isu {isu.__version__}: gyrocompass azimuth (east cone angle), case 1, latitude 45 deg")
for bias in biases_deg_h:
    b = isu.budget(orientation="case1", method="gyrocompass", set=[f"gyro.bias={bias}deg/h"])
    east = b["results"][0]["one_sigma"]["cone_angles_arcsec"]["east"]
    alone = math.degrees(bias / (15.0 * math.cos(math.radians(45)))) * 3600  # rad -> arcsec
    east_arcsec.append(east)
    print(f"gyro bias {bias:g} deg/h  {east:9.2f} arcsec one-sigma  (the bias term alone {alone:9.2f})")

if "--no-plot" not in sys.argv:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not installed: no plot")
    else:
        plt.loglog(biases_deg_h, east_arcsec, "o-")
        plt.xlabel("gyro bias one-sigma (deg/h)")
        plt.ylabel("gyrocompass azimuth one-sigma (arcsec)")
        plt.grid(True, which="both")
        plt.savefig("what_if.png", dpi=100)
        print("wrote what_if.png")
