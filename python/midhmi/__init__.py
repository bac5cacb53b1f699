"""midhmi from Python: the C++ library's own code, NumPy arrays in and out.

    import midhmi
    r = midhmi.read_recording("S01_session1.h5")
    d = midhmi.Decoder(midhmi.default_model_for(r.emg.channels))
    out = d.decode(r)                       # the columns of `midhmi decode`, as arrays

Recordings (read_recording, write_recording, Recording and its streams),
the Decoder, calibrate(), HandPoseEstimator, features (FeatureExtractor,
feature) and the classical classifiers, train() and TrainingSet, model
files (model_metadata); the PyTorch side is ``midhmi.torch`` (imported on
first use). Conventions as everywhere in midhmi: time in seconds, sEMG
float32 in microvolts, other samples float64, quaternions (w, x, y, z).
Errors are midhmi.Error (a RuntimeError), midhmi.InputError and
midhmi.ConfigError (both also ValueErrors), with the C++ messages.
docs/python.md has the details.
"""

from .recording import (EmgStream, ForceStream, ImuStream, LabelStream, MocapStream,  # noqa: F401
                        Recording, TruthStream)

try:
    from ._midhmi import *  # noqa: F401,F403
    from ._midhmi import __version__  # noqa: F401
    _extension_error = None
except ImportError as e:  # the pure-Python parts (midhmi.torch) still work without it
    _extension_error = e


def __getattr__(name):
    # midhmi.torch on first use, so that `import midhmi` does not import PyTorch.
    if name == "torch":
        import importlib
        return importlib.import_module(".torch", __name__)
    if _extension_error is not None and not name.startswith("__"):
        raise ImportError("midhmi.%s needs the compiled extension midhmi._midhmi, which does not load: %s "
                          "(build the target midhmi_python and put build/python on PYTHONPATH, or "
                          "`cmake --install`: docs/python.md)" % (name, _extension_error)) from _extension_error
    raise AttributeError("module 'midhmi' has no attribute %r" % name)
