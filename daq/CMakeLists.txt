# rig::daq — see DESIGN.md; sources under src/, public headers under include/rig/daq/.
