"""Compile-time switches: one per feature a study holds fixed for all its runs.

The kernels test a feature's run-time flag behind its switch, ``if ACTUATOR and p.act_on:``.
In the generic kernels every switch is ``True`` (this module's values): the flag decides, as
it always did. ``core.jit.specialise_tree`` compiles copies of a kernel with some switches
bound to ``False``; numba then prunes those branches before it types them, so a scenario
compiles only the features it uses (the first compilation of ``shipland run landing`` is
several times shorter). A switch is set ``False`` only where the flag is off for every run of
the study, so a specialised kernel computes what the generic one does
(tests/numerics/test_specialise.py: bit for bit); ``sim.kernel.loop.switches_of`` chooses
them from a scenario's records.
"""

#: the actuator model in the truth plant (``actuator.enabled``: ``p.act_on``)
ACTUATOR = True
#: the aero wind (``wind.model = "aero"``: ``p.aero_on``, the airwake, the air velocity)
AERO = True
#: the spectral ship's knot table (``ship.model = "spectral"``)
SPECTRAL_SEA = True
#: actuator faults (``faults.start`` within the run)
FAULTS = True
#: quiescent-period timing of the descent (``mission.timing = "quiescent"``)
QUIESCENT = True
#: the paper's descent, the RAC (``mission.descent`` not "tracking")
RAC = True
#: the touchdown monitor, the wave-off and the gust gate (``mission.wave_off``, ``gust_gate``)
WAVE_OFF = True
#: the sliding-mode cascade (``cascade.rpc_step``: fixed-time, finite-time, adaptive SMC)
CASCADE = True
#: the cascade's comparator laws (finite-time, adaptive SMC)
COMPARATORS = True
#: the open-loop law
OPEN_LOOP = True
#: the PID baseline
PID = True
#: the LQR baseline
LQR = True

#: every switch, in the order of a specialisation's key
NAMES = (
    "ACTUATOR",
    "AERO",
    "SPECTRAL_SEA",
    "FAULTS",
    "QUIESCENT",
    "RAC",
    "WAVE_OFF",
    "CASCADE",
    "COMPARATORS",
    "OPEN_LOOP",
    "PID",
    "LQR",
)
#: the generic kernels' switches (every feature compiled in)
GENERIC = (True,) * len(NAMES)


def key(values):
    """A specialisation's short name: the switches as a hexadecimal bit mask ("fff": generic)."""
    return format(sum(1 << i for i, v in enumerate(values) if v), "03x")
