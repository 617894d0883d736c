"""The harmonic decomposition of the assembled operator (docs/theory.md, section 9): the
disks' real DFT, the independent harmonic blocks of the transformed pencil, their whirl
halves, and the block-diagonal pencil of some blocks that modes in harmonic coordinates live
on."""
