"""Hard cases and fuzzing: numerical edge cases stay finite, bad input gets a clear error.

One module per area. The numerics (each test asserts finiteness and a stated tolerance, or the
documented fallback):

- ``test_pose_hard``      markers 80–89.9° from frontal, nearly collinear corners, distant and
                          tiny markers, noisy corners, homography conditioning, both IPPE branches
                          near the frontal ambiguity, continuous mode after lost frames;
- ``test_tracking_hard``  the tracker across lost frames, pose jumps and hostile frames;
- ``test_camera_hard``    strong v1 distortion round trips at the image corners, extreme resizes,
                          degenerate clip planes;
- ``test_geometry_hard``  screen-space bounding boxes crossing the near plane, behind the camera,
                          around it, collapsing to a point;
- ``test_fold_hard``      the cube-map fold with the SSBB on or past the image edge, or zero-area;
- ``test_shading_hard``   the shader formulas in numpy mirrors (``_mirror.py``) at fp64, fp32,
                          fp20 and fp16: reflect / refract at grazing angles, η → 1, η < 1, total
                          internal reflection, thickness fallbacks, RGBA8 depth packing;
- ``test_shading_gl``     the same through the shaders themselves on the ``gl`` fixture
                          (``shaders/probe.frag`` includes ``glsl_es/include/*.glsl``; llvmpipe
                          runs highp as fp32, mediump as fp16), and ``refraction.frag``'s
                          fallbacks;
- ``test_cost_hard``      the cost model on empty traces, zero fragments and enormous counts;
- ``test_android_hard``   view angles near 0° and 180°, display transforms, YUV extremes.

The parsers (only AndarError subclasses may escape, naming the file / key / value; nothing may
hang): ``test_fuzz_camera`` (camera_para.dat v1–v5, YAML, JSON), ``test_fuzz_files`` (.patt,
OBJ, scene YAML, profile YAML, YUV buffers), ``test_fuzz_shader_loader`` (``#include`` graphs,
cycles, depth, defines, the manifest), ``test_fuzz_cli`` (the ``andar`` command line).
``tests/test_cli_errors.py`` and ``tests/test_atomic_output.py`` hold the CLI error contract
and the no-half-written-output contract.

Hypothesis profiles (defined in ``tests/conftest.py``, chosen with ``HYPOTHESIS_PROFILE``):

``ci`` (the default)
    40 examples per test, derandomized (the same examples on every run, no example database
    needed), no per-example deadline. This folder plus the two CLI modules run in well under
    three minutes on two cores (about 40 s here)::

        pytest tests/hardcases tests/test_cli_errors.py tests/test_atomic_output.py

``thorough``
    2000 random examples per test (new ones on every run; failures are saved in the local
    ``.hypothesis/`` database and replayed first next time). Run it before a release or after
    touching a numerical routine or a parser; expect tens of minutes::

        HYPOTHESIS_PROFILE=thorough pytest tests/hardcases

Hangs are caught independently of the profile: every parser call runs under a wall-clock
alarm (:func:`tests.hardcases._guards.time_limit`, SIGALRM), so an input that loops forever
fails its test instead of stalling the run.
"""
