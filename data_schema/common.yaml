# Rules every graintrace HDF5 file follows; merged into each kind's schema by libs/io.
schema: graintrace.common
version: 1
abstract: true
description: >
  Every file carries its kind in the root attributes `schema` (string) and `schema_version`
  (int64), H5MD metadata (/h5md with version [1, 1], /h5md/creator with the producing program
  and its version, /h5md/author), and provenance. /provenance holds what defines the result:
  program, version (git describe at build time), the resolved parameters as canonical YAML with
  every default written out, the driver fingerprint ("" when run by hand) and, in
  /provenance/inputs/<k>, the path and SHA-256 of each input file. /provenance/run holds what
  varies from run to run (command line, host, start and finish time, wall and CPU seconds: a stage resumed from
  checkpoints records its totals over every run; files of writers before cpu_seconds lack it),
  kept apart
  so comparisons of results can skip it. Every dataset has a `unit` attribute (SI; "1" for
  dimensionless numbers, "" for identifiers and flags). Strain sign: the simulation records
  eps11 (negative in compression); in the analysis outputs (journal, kinematics, graph) every
  reference_strain, elapsed_strain and interval edge is s = -eps11 (compression positive, as
  the paper plots), and a dataset named `strain` says in its description which it holds.
  dimensionless numbers, "" for identifiers and flags). No float dataset holds NaN or
  infinity unless its rule says `nonfinite: true` (a statistic of an empty set, raw kernel
  state): writers refuse such a file (exit 3) and readers reject it (exit 2).
dimensions: {}
groups:
  /:
    attributes:
      schema: {type: string}
      schema_version: {type: int64}
  /h5md:
    attributes:
      version: {type: int64, shape: [2]}
  /h5md/creator:
    attributes:
      name: {type: string}
      version: {type: string}
  /provenance:
    attributes:
      program: {type: string}
      version: {type: string}
      parameters: {type: string}
      fingerprint: {type: string}
  /provenance/inputs:
    attributes:
      count: {type: int64}
  /provenance/run:
    attributes:
      command_line: {type: string}
      host: {type: string}
      started_utc: {type: string}
      finished_utc: {type: string}
      wall_seconds: {type: float64}
      cpu_seconds: {type: float64, required: false}
datasets: {}
