"""Package data: ``frigate_rao.nc``, the frigate-sized Wigley hull's hydrodynamic
coefficients and RAOs (Capytaine; regenerate with ``python scripts/hydro/frigate_raos.py``),
read by ``shipland.disturbances.sea.load_rao``."""
