"""ParaView's own reader on a shock run's series (frames.pvd from shock --vtk).

    pvpython scripts/docs/paraview_series.py RUN_DIR [--screenshot PNG]
    (headless: xvfb-run -a pvpython ...)

Opens RUN_DIR/frames.pvd with ParaView's PVD reader and checks what a user
would see: the times of the series, the three parts (the grains, the walls,
the source sheet), the grains' point count and arrays against the run's
LAMMPS text dump at the same time (ids, velocities to the last bit: the
.vtp frames hold the run's doubles), the walls' polygons. With --screenshot
it renders the last frame: the grains as spheres of their radius coloured
by speed, the floor and end walls and the source sheet, and saves the
picture. Exit status 0 when every check holds, 1 otherwise.
"""
import glob
import math
import os
import sys

from paraview import servermanager as sm
from paraview import simple
from vtk.numpy_interface import dataset_adapter as dsa


def fail(why):
    print("paraview_series: " + why)
    sys.exit(1)


def dump_frame(path):
    """id -> (x, y, z, vx, vy, vz) of a LAMMPS dump custom file's one frame."""
    with open(path) as f:
        lines = f.read().splitlines()
    k = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS")))
    cols = lines[k].split()[2:]
    rows = {}
    for l in lines[k + 1:]:
        v = l.split()
        if len(v) != len(cols):
            continue
        d = dict(zip(cols, v))
        rows[int(d["id"])] = tuple(float(d[c]) for c in ("x", "y", "z", "vx", "vy", "vz"))
    return rows


def main():
    args = sys.argv[1:]
    if not args:
        fail("usage: pvpython paraview_series.py RUN_DIR [--screenshot PNG]")
    run = args[0]
    shot = args[args.index("--screenshot") + 1] if "--screenshot" in args else None
    pvd = os.path.join(run, "frames.pvd")
    if not os.path.isfile(pvd):
        fail("no " + pvd + " (run shock with --dump-at ... --vtk)")

    reader = simple.PVDReader(FileName=pvd)
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues) if reader.TimestepValues else [0.0]
    dumps = sorted(glob.glob(os.path.join(run, "dump_*.dump")))
    print("series: %d times %s, %d text dumps beside it" % (len(times), ", ".join("%g" % t for t in times), len(dumps)))
    if len(times) != len(dumps):
        fail("the series has %d times, the run wrote %d dumps" % (len(times), len(dumps)))

    for t, dump in zip(times, dumps):
        reader.UpdatePipeline(t)
        data = sm.Fetch(reader)
        # the PVD parts come as blocks of a multiblock dataset: 0 grains, 1 walls, 2 source sheet
        blocks = [data.GetBlock(i) for i in range(data.GetNumberOfBlocks())]
        if len(blocks) < 2:
            fail("t = %g: %d parts, expected the grains and the walls at least" % (t, len(blocks)))
        grains = dsa.WrapDataObject(blocks[0])
        ref = dump_frame(dump)
        n = grains.GetNumberOfPoints()
        if n != len(ref):
            fail("t = %g: %d points in the frame, %d particles in %s" % (t, n, len(ref), dump))
        ids = grains.PointData["id"]
        v = grains.PointData["velocity"]
        x = grains.Points
        worst = 0.0
        for i in range(n):
            r = ref[int(ids[i])]
            for a in range(3):
                # the dump prints 17 significant digits: equal to the double
                worst = max(worst, abs(x[i][a] - r[a]), abs(v[i][a] - r[3 + a]))
        if worst != 0.0:
            fail("t = %g: the frame and the dump differ by %g" % (t, worst))
        walls = blocks[1]
        print("t = %g: %d grains (arrays %s), positions and velocities equal to %s; walls %d polygons%s" % (
            t, n, ", ".join(grains.PointData.keys()), os.path.basename(dump), walls.GetNumberOfCells(),
            "; source sheet %d polygons" % blocks[2].GetNumberOfCells() if len(blocks) > 2 and blocks[2] else ""))

    if shot:
        t = times[-1]
        view = simple.GetActiveViewOrCreate("RenderView")
        view.ViewSize = [1600, 700]
        view.Background = [1, 1, 1]
        view.OrientationAxesVisibility = 0
        view.ViewTime = t
        parts = []
        for i, name in enumerate(("grains", "walls", "sheet")):
            e = simple.ExtractBlock(Input=reader)
            e.Selectors = ["/Root/Block%d" % i] if hasattr(e, "Selectors") else None
            if not hasattr(e, "Selectors"):
                e.BlockIndices = [i + 1]
            parts.append(e)
        speed = simple.Calculator(Input=parts[0])
        speed.ResultArrayName = "speed"
        speed.Function = "mag(velocity)"
        glyph = simple.Glyph(Input=speed, GlyphType="Sphere")
        glyph.ScaleArray = ["POINTS", "radius"]
        glyph.ScaleFactor = 2.0
        glyph.GlyphMode = "All Points"
        glyph.GlyphType.ThetaResolution = 10
        glyph.GlyphType.PhiResolution = 8
        gd = simple.Show(glyph, view)
        simple.ColorBy(gd, ("POINTS", "speed"))
        lut = simple.GetColorTransferFunction("speed")
        lut.ApplyPreset("Viridis (matplotlib)", True)
        gd.SetScalarBarVisibility(view, True)
        bar = simple.GetScalarBar(lut, view)
        bar.Title = "speed [m/s]"
        bar.ComponentTitle = ""
        bar.TitleColor = bar.LabelColor = [0, 0, 0]
        w = simple.Show(parts[1], view)
        w.Opacity = 0.25
        w.DiffuseColor = w.AmbientColor = [0.5, 0.5, 0.5]
        s = simple.Show(parts[2], view)
        s.DiffuseColor = s.AmbientColor = [0.85, 0.2, 0.2]
        s.Opacity = 0.6
        simple.Text(Text="shock --vtk: t = %.4f s after the start (ParaView %s, frames.pvd)" % (
            t, ".".join(str(k) for k in sm.vtkSMProxyManager.GetVersionMajor() and (
                sm.vtkSMProxyManager.GetVersionMajor(), sm.vtkSMProxyManager.GetVersionMinor()))))
        txt = simple.Show(simple.GetActiveSource(), view)
        txt.Color = [0, 0, 0]
        txt.FontSize = 14
        view.CameraPosition = [1.0, -0.2, 0.5]
        view.CameraFocalPoint = [0.0, 0.05, 0.02]
        view.CameraViewUp = [0, 0, 1]
        view.ResetCamera()
        simple.Render(view)
        simple.SaveScreenshot(shot, view, ImageResolution=[1600, 700])
        print("screenshot: " + shot)
    print("ParaView's reader opens the series: every check holds")


if __name__ == "__main__":
    main()
