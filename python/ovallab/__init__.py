"""ovallab: DEM of oval grains in a periodic cell, from Python.

The same engine and protocol as the ovallab command line (a run is ovallab::Run), so a run
stepped here has the bits of `ovallab run` on the same scene::

    import ovallab
    run = ovallab.Run(ovallab.Scene("assets/scenes/quick.toml"))
    run.until("reversal")            # or run.step(1000)
    run.sx, run.theta                # read-only numpy views of the engine's arrays (no copy)
    run.set_state(vx=v)              # an explicit edit of the state (see its docstring)
    run.contacts()["fn"]             # the contacts' normal forces (N)
    run.series()                     # the series so far (a DataFrame with pandas)
    run.fabric()["all"]["a_c"]       # the fabric (a_c, a_n, a_t, a_l, a_p; strong and weak)
    image = run.render(960, 540)     # an RGB frame, drawn through OSMesa

Errors raise ovallab.Error with the command line's messages.
"""
from ._ovallab import (Error, Run, Scene, __version__, commit, fabric_of, has_renderer, keys, read_run,
                       read_series, read_snapshot, shear_measures, snapshot_fabric, snapshot_fabric_contacts,
                       snapshot_rose)

__all__ = ["Error", "Run", "Scene", "keys", "read_run", "read_series", "read_snapshot", "fabric_of",
           "snapshot_fabric", "snapshot_fabric_contacts", "snapshot_rose", "shear_measures", "__version__", "commit",
           "has_renderer"]
