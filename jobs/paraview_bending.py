"""A picture (or an animation) of a bending run's fibres with ParaView, like the seed's
Fig. 4: the spheres coloured by the magnitude of the drag on them, the bonds as lines,
seen along y (the flow goes along x, the fibres stand on z = 0). Run with pvbatch
(under xvfb-run where there is no display):

  xvfb-run -a pvbatch jobs/paraview_bending.py RUN [--out fibres.png] [--frames DIR] [--color force_drag]
                                                    [--stretch-x 10]

RUN is a bending run's output directory written with -output_interval > 0 (its
particles_series.xmf, and bonds_series.xmf if written). --frames writes one PNG per
time step (an animation). The script prints the number of time steps of each series
it opened."""
import argparse, os, sys

from paraview.simple import (ColorBy, CreateView, GetColorTransferFunction, GetScalarBar, Render, SaveScreenshot,
                             Show, Transform, XDMFReader)

ap = argparse.ArgumentParser()
ap.add_argument("run")
ap.add_argument("--out", default="fibres.png")
ap.add_argument("--frames", default=None, help="directory for one PNG per time step")
ap.add_argument("--color", default="force_drag")
ap.add_argument("--size", default="900,900")
ap.add_argument("--stretch-x", type=float, default=10.0,
                help="x drawn this many times its length, so that a small deflection shows (1: true scale)")
a = ap.parse_args()

series = {}
for kind in ("particles", "fields", "bonds"):
    path = os.path.join(a.run, f"{kind}_series.xmf")
    if os.path.exists(path):
        r = XDMFReader(FileNames=[path])
        r.UpdatePipelineInformation()
        series[kind] = r
        print(f"{kind}_series: {len(r.TimestepValues)} time steps")
if "particles" not in series:
    sys.exit(f"{a.run}: no particles_series.xmf (run the bending scene with -output_interval > 0)")
times = list(series["particles"].TimestepValues)

w, h = (int(v) for v in a.size.split(","))
view = CreateView("RenderView")
view.ViewSize = [w, h]
view.OrientationAxesVisibility = 1
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass


def stretched(source):
    t = Transform(Input=source)
    t.Transform.Scale = [a.stretch_x, 1, 1]
    t.TransformAllInputVectors = 0  # the forces keep their magnitudes
    return t


p = Show(stretched(series["particles"]), view)
p.SetRepresentationType("Points")
p.RenderPointsAsSpheres = 1
p.PointSize = 6
ColorBy(p, ("POINTS", a.color, "Magnitude"))
lut = GetColorTransferFunction(a.color)
lut.ApplyPreset("Viridis (matplotlib)", True)
bar = GetScalarBar(lut, view)
bar.Title = f"|{a.color}| [N]"
bar.ComponentTitle = ""
bar.TitleColor = bar.LabelColor = [0, 0, 0]
p.SetScalarBarVisibility(view, True)
if "bonds" in series:
    b = Show(stretched(series["bonds"]), view)
    b.SetRepresentationType("Wireframe")
    b.ColorArrayName = ["POINTS", ""]
    b.AmbientColor = b.DiffuseColor = [0.4, 0.4, 0.4]
    b.LineWidth = 2

# Seen along +y: x to the right, z up; the range over all steps fixed so frames compare.
p.RescaleTransferFunctionToDataRangeOverTime()
view.CameraPosition = [0, -1, 0]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 0, 1]
view.CameraParallelProjection = 1


# One framing for every frame: the last step's (the largest deflection).
view.ViewTime = times[-1]
view.ResetCamera()


def frame(t, path):
    view.ViewTime = t
    Render(view)
    SaveScreenshot(path, view, ImageResolution=[w, h])


if a.frames:
    os.makedirs(a.frames, exist_ok=True)
    for k, t in enumerate(times):
        frame(t, os.path.join(a.frames, f"frame_{k:04d}.png"))
    print(f"wrote {len(times)} frames to {a.frames}")
frame(times[-1], a.out)
print(f"wrote {a.out} (t = {times[-1]:.6g} s)")
