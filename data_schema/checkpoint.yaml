# A checkpoint of a long stage: everything needed to continue it bit for bit.
schema: graintrace.checkpoint
version: 1
description: >
  Written every `checkpoint_minutes` of wall time next to a stage's output (OUTPUT.checkpoint)
  and removed when the stage completes. /kernel/real and /kernel/integer hold the kernel's
  exact state (dem::KernelImage: one dataset per entry, entry names with '/' written as '.';
  the list and meaning are in libs/dem/src/checkpoint.cpp). /records holds what the stage
  recorded so far, in the layout of its output (for gt-triax: /records/series,
  /records/journal, /records/snapshots as in triax.yaml; for gt-compact: /records attributes
  settled_void_ratio and settled_steps, the void ratio and step of each friction-search stage
  settled so far, empty lists before the first). The stage resumes only from a
  checkpoint whose `resume_key` (SHA-256 of program version, resolved parameters and input
  hashes) matches the run asked for; /stage attributes hold its own counters, and
  `image_sha256` (when present) the SHA-256 of the kernel entries (name, then bytes), checked
  at resume so a damaged checkpoint is named as such. Kernel entries are raw state and may hold
  infinities (unset bounds), so they are exempt from the no-NaN rule.
dimensions: {}
groups:
  /kernel/real: {}
  /kernel/integer: {}
  /records: {}
  /stage:
    attributes:
      resume_key: {type: string}
      step: {type: int64}
      next_snapshot: {type: int64}
datasets:
  /kernel/real/*:
    dtype: float64
    shape: [n*]
    unit: ""
    required: false
    nonfinite: true
    description: one kernel entry (documented in libs/dem/src/checkpoint.cpp)
