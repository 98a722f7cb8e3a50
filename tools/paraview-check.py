# A manual check (docs/running.md): open a run's snapshots.pvd in ParaView, check the grain
# and contact counts of its last snapshot against the CSV, and draw the grains as ellipse glyphs
# (coloured by fn_sum) and the contacts as lines (by fn) into a PNG.
#   xvfb-run -a -s "-screen 0 1024x1024x24" pvpython tools/paraview-check.py RUN_DIR out.png
# (xvfb-run's default 8-bit screen made one start in three abort in CreateAWindow)
import os
import sys
from paraview.simple import *
run = sys.argv[1]
pvd = PVDReader(FileName=os.path.join(run, "snapshots.pvd"))
pvd.UpdatePipelineInformation()
times = pvd.TimestepValues
print("time steps:", len(times), times[:3], "...")
t = times[-1]
pvd.UpdatePipeline(t)
info = pvd.GetDataInformation()
print("blocks points/cells at last time:", info.GetNumberOfPoints(), info.GetNumberOfCells())
snaps = sorted(os.listdir(os.path.join(run, "snapshots")), key=int)
last = os.path.join(run, "snapshots", snaps[-1])
g = XMLUnstructuredGridReader(FileName=os.path.join(last, "grains.vtu"))
c = XMLUnstructuredGridReader(FileName=os.path.join(last, "contacts.vtu"))
g.UpdatePipeline(); c.UpdatePipeline()
n_csv = sum(1 for _ in open(os.path.join(last, "particles.csv"))) - 1
m_csv = sum(1 for _ in open(os.path.join(last, "contacts.csv"))) - 1
ng = g.GetDataInformation().GetNumberOfPoints(); mc = c.GetDataInformation().GetNumberOfCells()
print("grains", ng, "csv", n_csv, "; contacts", mc, "csv", m_csv)
assert ng == n_csv and mc == m_csv
print("grain arrays:", [a for a in g.PointData.keys()])
print("contact arrays:", [a for a in c.CellData.keys()])
rv = CreateView("RenderView"); rv.ViewSize = [800, 800]; rv.OrientationAxesVisibility = 0
gl = Glyph(Input=g, GlyphType="2D Glyph"); gl.GlyphType.GlyphType = "Circle"; gl.GlyphType.Filled = 1
gl.OrientationArray = ["POINTS", "orientation"]; gl.ScaleArray = ["POINTS", "half_axes"]
gl.VectorScaleMode = "Scale by Components"; gl.ScaleFactor = 2.0; gl.GlyphMode = "All Points"
d = Show(gl, rv); ColorBy(d, ("POINTS", "fn_sum"))
dc = Show(c, rv); ColorBy(dc, ("CELLS", "fn")); dc.LineWidth = 2
ResetCamera(rv); Render(rv)
SaveScreenshot(sys.argv[2], rv, ImageResolution=[800, 800])
print("wrote", sys.argv[2])
