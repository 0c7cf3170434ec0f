# porous-flow library: see docs/flow_library.md
