"""ParaView's own reader on a shock run's series (frames.pvd from shock --vtk).

    pvpython scripts/docs/paraview_series.py RUN_DIR [--screenshot PNG [--speed-range VMAX]]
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
import os
import sys

from paraview import servermanager as sm
from paraview import simple
from vtk.numpy_interface import dataset_adapter as dsa

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from graindem.dump import last_frame  # noqa: E402  (the checkout's package, beside this script)


def fail(why):
    print("paraview_series: " + why)
    sys.exit(1)


def leaf_blocks(data):
    """The datasets of a (nested) multiblock, depth first."""
    if data is None:
        return []
    if data.IsA("vtkMultiBlockDataSet"):
        out = []
        for i in range(data.GetNumberOfBlocks()):
            out += leaf_blocks(data.GetBlock(i))
        return out
    return [data]


def dump_frame(path):
    """id -> (x, y, z, vx, vy, vz) of the last frame of a dump, read by the
    project's own reader (python/graindem)."""
    f = last_frame(path)
    cols = [f[c] for c in ("x", "y", "z", "vx", "vy", "vz")]
    return {int(k): tuple(float(c[r]) for c in cols) for r, k in enumerate(f.ids())}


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

    last = {}
    for t, dump in zip(times, dumps):
        reader.UpdatePipeline(t)
        leaves = {}
        for block in leaf_blocks(sm.Fetch(reader)):
            a = dsa.WrapDataObject(block)
            kind = ("grains" if "id" in a.PointData.keys() else "walls" if "wall" in a.CellData.keys()
                    else "sheet" if "sheet" in a.CellData.keys() else "other")
            leaves[kind] = a
        if "grains" not in leaves or "walls" not in leaves:
            fail("t = %g: ParaView shows %s; the grains and the walls must both be there" % (t, sorted(leaves)))
        grains = leaves["grains"]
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
        if t > 0 and "sheet" not in leaves:
            fail("t = %g: no source sheet after the start" % t)
        print("t = %g: %d grains (arrays %s), positions and velocities equal to %s; walls %d polygons%s" % (
            t, n, ", ".join(grains.PointData.keys()), os.path.basename(dump), leaves["walls"].GetNumberOfCells(),
            "; source sheet %d polygon(s)" % leaves["sheet"].GetNumberOfCells() if "sheet" in leaves else ""))
        last = {"time": t, "dump": dump}

    if shot:
        # the last frame's own files, drawn as ParaView draws the series
        t = last["time"]
        stem = os.path.basename(last["dump"])[len("dump_"):-len(".dump")]
        view = simple.GetActiveViewOrCreate("RenderView")
        view.ViewSize = [1600, 600]
        view.Background = [1, 1, 1]
        try:
            view.UseColorPaletteForBackground = 0
        except AttributeError:
            pass
        view.OrientationAxesVisibility = 0
        frame = simple.XMLPolyDataReader(FileName=[os.path.join(run, "dump_" + stem + ".vtp")])
        speed = simple.Calculator(Input=frame)
        speed.ResultArrayName = "speed"
        speed.Function = "mag(velocity)"
        glyph = simple.Glyph(Input=speed, GlyphType="Sphere")
        glyph.ScaleArray = ["POINTS", "radius"]
        glyph.ScaleFactor = 2.0
        glyph.GlyphMode = "All Points"
        glyph.GlyphType.ThetaResolution = 12
        glyph.GlyphType.PhiResolution = 8
        g = simple.Show(glyph, view)
        simple.ColorBy(g, ("POINTS", "speed"))
        lut = simple.GetColorTransferFunction("speed")
        lut.ApplyPreset("Viridis (matplotlib)", True)
        top = float(args[args.index("--speed-range") + 1]) if "--speed-range" in args else None
        if top:  # the piston's own speed would wash out the wave's
            lut.AutomaticRescaleRangeMode = "Never"
            lut.RescaleTransferFunction(0.0, top)
        g.SetScalarBarVisibility(view, True)
        bar = simple.GetScalarBar(lut, view)
        bar.Title = "speed [m/s]"
        bar.ComponentTitle = ""
        bar.TitleColor = [0, 0, 0]
        bar.LabelColor = [0, 0, 0]
        walls = simple.Show(simple.XMLPolyDataReader(FileName=[os.path.join(run, "walls.vtp")]), view)
        walls.Opacity = 0.2
        walls.AmbientColor = walls.DiffuseColor = [0.4, 0.4, 0.4]
        sheet_file = os.path.join(run, "source_" + stem + ".vtp")
        if os.path.isfile(sheet_file):
            sheet = simple.Show(simple.XMLPolyDataReader(FileName=[sheet_file]), view)
            sheet.AmbientColor = sheet.DiffuseColor = [0.85, 0.15, 0.15]
            sheet.Opacity = 0.5
        label = simple.Text(Text="%s, t = %.4f s after the start: grains coloured by speed, walls grey, source "
                            "sheet red (ParaView %s)" % (os.path.basename(os.path.abspath(run)), t,
                                                         "%d.%d" % (simple.GetParaViewVersion().major, simple.GetParaViewVersion().minor)))
        lab = simple.Show(label, view)
        lab.Color = [0, 0, 0]
        lab.FontSize = 13
        # a side view across the channel (y along the picture, z up), as the paper draws it
        b = frame.GetDataInformation().GetBounds()
        cx, cy, cz = (b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2
        view.CameraFocalPoint = [cx, cy, cz]
        view.CameraPosition = [cx + 5 * (b[3] - b[2]), cy, cz]
        view.CameraViewUp = [0, 0, 1]
        view.CameraParallelProjection = 1
        size = [1400, int(min(900, max(360, 1400 * 1.25 * (b[5] - b[4]) / (b[3] - b[2]) + 120)))]
        view.ViewSize = size
        view.ResetCamera(b[0], b[1], b[2], b[3], b[4], b[5])
        simple.Render(view)
        simple.SaveScreenshot(shot, view, ImageResolution=size)
        print("screenshot: " + shot)
    print("ParaView's reader opens the series: every check holds")


if __name__ == "__main__":
    main()
