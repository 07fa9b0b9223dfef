"""Numerical tolerances, limits and model defaults, in one place and used by name.

Every value here is a documented choice where the paper (Matas et al. 2017) is silent; the
ones a user may want to change are exposed as fields of :class:`rockfall.Params`.
"""

#: Gravitational acceleration (m/s2).
GRAVITY = 9.81

#: Joules per kilojoule. Energies are kJ for the user (Params, outputs) and J inside the
#: kernel; rockfall.simulate._param_vector converts the one parameter in kJ (the threshold of
#: Eq. 4). The kernel converts its own energies back to kJ for the outputs.
J_PER_KJ = 1e3

# --- Map scale --------------------------------------------------------------------------
#: A DEM whose CRS has map units of metres but a scale at the DEM's centre farther from true
#: than this factor (either way, east or north; 1/cos(lat) for Mercator: 1.35 at 42 deg) is
#: refused: distances, slopes and areas would be off by it. 1 % is ten times the largest
#: scale error inside a UTM zone (0.1 %).
MAX_MAP_SCALE_FACTOR = 1.01

# --- Ground contact ---------------------------------------------------------------------
#: Flights find their contact exactly (kernel.propagate.fly). A block this close to the
#: surface (m) is on it: a piece starts on the ground, or a sliding block takes off only when
#: its free fall would clear the surface by more than this.
CONTACT_TOLERANCE_M = 1e-5

# --- Contact (rolling / sliding) phase ---------------------------------------------------
#: A contact step moves the block at most this fraction of the smaller cell side; it also
#: ends where its box ends (a patch or a half cell, see CONTACT_WALK_PATCHES; kernel.propagate:
#: the walk of the contact phase), so with 1.5 a step is in practice one box: a patch is one
#: cell wide, 1.04 cells along the path on a 16 deg slope and 1.41 across its diagonal (with
#: 1.0, two steps crossed most patches of a slope, one long and one short).
CONTACT_STEP_FRACTION = 1.5
#: The contact phase walks whole patches (the bilinear surface between four cell centres,
#: inside which no slope break lies) where the four raster cells a patch overlaps have the same
#: class (kernel.propagate.uniform_patch); elsewhere, half cells, so that a step ends where the
#: friction changes. False: half cells everywhere (about twice the contact steps on uniform
#: ground, for the same physics).
CONTACT_WALK_PATCHES = True
#: After a rebound, a normal speed below this (m/s) means the block no longer flies: it
#: enters the contact phase (when rolling is on). 1 m/s is a bounce of about 5 cm.
ROLL_NORMAL_SPEED = 1.0
#: While in contact, a speed component into the new surface larger than this (m/s) is an
#: impact (rebound, breakage check), not a smooth change of direction at the same speed; a
#: block that took off from the contact phase and lands slower than this (normal speed) is
#: back in contact, not in an impact.
CONTACT_IMPACT_SPEED = 1.0
#: At a slope break in the contact phase, a velocity leaving the patch ahead at an angle
#: larger than this (rad) takes off; a smaller one is the rounding of a plane (the patches
#: of a planar DEM meet at about 1e-16 rad) and goes on along the ground.
CONTACT_TAKEOFF_ANGLE = 1e-9
#: A piece in the contact phase that makes this many steps without leaving a cell's width of
#: where they began is caught in a hollow or a crease of the bilinear surface (swinging or
#: circling ever shorter): it is at rest there.
CONTACT_HOLLOW_STEPS = 256

# --- Kernel numerics: the tolerances of the walk (kernel.propagate) --------------------------
#: Below this speed (m/s) a piece in the contact phase is at rest as far as take-off and the
#: direction of friction go: rebounds with Rn, Rt near 0 leave velocities of 1e-300 m/s whose
#: squares underflow to 0, and a "take-off" at such a speed would be a flight of no length.
SPEED_FLOOR_M_S = 1e-9
#: A position within this fraction of a half cell of its boundary is on it (the velocity
#: decides which half cell it is in).
HALF_CELL_BOUNDARY_TOLERANCE = 1e-12
#: A contact step moving away from a boundary it starts on, whose ground track turns back
#: onto it within this fraction of the step, leaves through it at once (rounding).
CONTACT_TURN_BACK = 1e-9
#: Added to an acceleration (m/s2) before dividing by it, and the speed (m/s) under which a
#: breakage's cone has no axis of its own (the normal is taken): guards against 0 / 0.
KERNEL_TINY = 1e-12
#: Steps in a row that leave their half cell at once (along a boundary, or straight back
#: through it) before a piece is at rest in a hollow of the surface.
ZERO_RUN_MAX = 8
#: Flights of no length a released block's pieces may make before the kernel gives up on
#: the piece (status `limit`). None happen by design (make bench counts them): a guard that
#: the loop always ends.
ZERO_FLIGHTS_MAX = 16
#: Passes of a piece's loop (flights, contact steps, impacts, changes of half cell) per
#: allowed contact step before the piece is given up (status `limit`): never reached by
#: design, a guard that the loop always ends.
LOOP_PASSES_PER_CONTACT_STEP = 4

# --- Safety limits (status `limit`) --------------------------------------------------------
MAX_IMPACTS = 5000
MAX_TIME_S = 1200.0
MAX_PATH_M = 50000.0
MAX_CONTACT_STEPS = 2_000_000

# --- Restitution: size effect and perturbation ----------------------------------------------
#: Reference volume (m3) at which the size law equals the table value.
REFERENCE_VOLUME_M3 = 1.0
#: Relative change of rn and rt from the reference volume to a very large (or very small)
#: block: r(V) = r0 * (1 + s * tanh(log10(V / Vref) / DECADES)).
SIZE_EFFECT = 0.1
#: Number of decades of volume over which the size effect develops (tanh scale).
SIZE_EFFECT_DECADES = 2.0
#: The size law never raises a coefficient above this (unless the table value itself is).
RESTITUTION_CEILING = 0.98

# --- Terrain roughness (coverage table columns rg70, rg20, rg10; docs/model.md) ----------------
#: The largest tilt (degrees) of the impact normal: atan(h / R) reaches it where an obstacle
#: is as high as the block's radius (CRSP's S = R), and a taller one tilts no more.
ROUGHNESS_MAX_TILT_DEG = 45.0

# --- Fragmentation ----------------------------------------------------------------------------
#: Default breakage energy loss coefficient C_b (Eq. 2). The paper gives no value; 0.1 is a
#: tenth of the impact energy, in the range Giacomini et al. (2009) report as roughly constant.
BREAKAGE_ENERGY_LOSS = 0.1
#: Default largest number of final pieces one released block may break into.
MAX_FRAGMENTS_PER_BLOCK = 5_000
#: Run-wide budget of final pieces: MAX_FRAGMENTS is lowered (with a warning) where
#: released blocks x MAX_FRAGMENTS would exceed it, so memory stays bounded.
MAX_PIECES_TOTAL = 20_000_000

# --- Raster summaries ----------------------------------------------------------------------
#: Fixed-point quanta for exact (order-independent) sums of energy (kJ) and height (m).
ENERGY_QUANTUM_KJ = 1e-6
HEIGHT_QUANTUM_M = 1e-6
#: Logarithmic histogram bins for the per-cell percentiles: values below the first edge go
#: into bin 0, the rest into three bins an octave (constant ratio 2^(1/3) = 1.26), up to
#: first edge x 2^OCTAVES (about 1e-3 kJ .. 3e7 kJ; 1 cm .. 8 km). The first edges are
#: powers of two, so that the bin of a value comes from its float exponent.
ENERGY_HIST_MIN_KJ = 2.0 ** -10
HEIGHT_HIST_MIN_M = 2.0 ** -7
ENERGY_HIST_OCTAVES = 35
HEIGHT_HIST_OCTAVES = 20
#: The raster merge runs on every thread; thread t owns every t-th band of this many grid
#: rows (bands interleave, so that the work is shared evenly along a slope). A piece's run of
#: records is cut into one segment per band it crosses, so wider bands mean fewer segments;
#: 64 rows took 15-20 % less merge time than 16 (the yardstick slope of 300 columns, the
#: example site's 400, the held-out-like grid's 1,600: 0.20 -> 0.17 s, 0.13 -> 0.11 s,
#: 0.74 -> 0.59 s, the fastest of several runs on 2 threads), 128 and 256 no less. The results
#: do not depend on it (a cell's records are merged in record order, whatever its band).
MERGE_BAND_ROWS = 64
#: The high percentile reported with max and mean.
HIGH_PERCENTILE = 95.0

# --- Work organisation ------------------------------------------------------------------------
#: First-attempt capacity per released block (pieces, raster cell records, path vertices);
#: blocks that need more are re-run with exactly what they need.
PIECES_PER_BLOCK_FIRST = 16
CELLS_PER_BLOCK_FIRST = 4096
#: Cell records one chunk may reserve (16 bytes each): 1 GiB of address space, taken at once
#: (untouched address space costs no memory); a chunk that needs more grows it.
CHUNK_RECORD_BUDGET = 64_000_000
#: A chunk that reserved more than this many times the cell records it wrote gives its
#: buffer's pages back (simulate._Arena.release): the scattered heads of mostly untouched
#: slices would keep their pages for the rest of the run.
SPARSE_ROOM_RATIO = 4
#: Pieces (tasks) a chunk's buffers of stop records and fragments first have room for.
CHUNK_TASKS_FIRST = 65_536
VERTICES_PER_BLOCK_FIRST = 4096
#: first-attempt room for a piece's crossing records when the run has barriers or evaluation
#: lines (pieces that cross more lines are run again with the room they need)
CROSSINGS_PER_PIECE_FIRST = 4
#: Trajectory lines are only recorded for runs up to this many released blocks.
MAX_TRAJECTORY_BLOCKS = 1000
#: Chunks (released blocks between progress reports, cancel checks and raster merges) are
#: sized to take about CHUNK_SECONDS each once the kernel runs, between MIN_CHUNK (or the
#: first chunk, if smaller) and MAX_CHUNK blocks. Chunking never changes a result.
CHUNK_SECONDS = 0.25
MIN_CHUNK = 8
MAX_CHUNK = 4096
#: A chunk's first size: about this many pieces (the expected pieces of a block, see
#: simulate._room_estimate), at least one block per thread and at most FIRST_CHUNK_MAX
#: blocks, so that progress moves when every block shatters into very many pieces.
PIECES_PER_FIRST_CHUNK = 20_000
FIRST_CHUNK_MAX = 32

# --- Sizing (rockfall.sizing: a run is refused before it starts if it would not fit) ----------
#: Bytes per released block: the release arrays (8 x 8), the run's per-block arrays (ground,
#: keys, release heights, room estimates and their temporaries, pieces per block: about
#: 120), two pools' counts (2 x 48) and slice offsets and capacities (2 x 48), rounded up.
BYTES_PER_BLOCK = 416
#: Bytes per final piece while its run lasts: its stop record in the chunk's arena (15 x 8),
#: its task row and its row among its parent's fragments (2 x 17 x 8), its counts, slice
#: offsets and capacities (13 x 8), the per-chunk copies and their concatenation (2 x 120),
#: the result's sorted stops (20 x 8) and the sort's index, rounded up.
BYTES_PER_PIECE = 920
#: Bytes per final piece of a finished run (its result's stops, kept until the writing).
BYTES_PER_PIECE_KEPT = 160
#: Bytes per DEM cell once: the run's summaries (56) and the merge of the runs' rasters (64).
BYTES_PER_CELL = 120
#: Bytes per DEM cell and run: the result's rasters (64) and its raster accumulator (cell
#: row and record, every cell passed: 136).
BYTES_PER_CELL_KEPT = 200
#: Seconds per final piece on one thread: 25 us measured on the 200 m x 120 m test slope
#: (2 m cells, tests/support/simulate_data.py; 3,000 whole blocks and 2.7 million fragments of 50 m3
#: blocks both cost 25-28 us a piece) on this project's 2-core machine. Longer paths cost more.
SECONDS_PER_PIECE = 25e-6
#: Runs estimated to take longer than this (s) are announced with a warning.
LONG_RUN_S = 120.0
