/* libjettison: the whole public API. Include this, or only the stage headers you use.
 * Conventions (errors, ownership, threads): docs/api.md. Frames and signs: docs/frames.md. */
#ifndef JETTISON_H
#define JETTISON_H

#include "jettison/core.h"   /* vectors, quaternions, inflow directions, errors, warnings */
#include "jettison/units.h"  /* unit strings at the edges */
#include "jettison/config.h" /* the YAML configuration loader */
#include "jettison/cfd.h"    /* step 1: OpenFOAM cases from a template, run, collected */
#include "jettison/samples.h" /* step 1: CFD force histories -> samples */
#include "jettison/polar.h"  /* step 1: samples -> spherical polars */
#include "jettison/polar_job.h" /* step 1: a polar from a configuration file */
#include "jettison/estimate.h" /* step 1 without CFD: store coefficients (Jorgensen), damping */
#include "jettison/panel.h"    /* step 1 without CFD: the fuselage's difference vector (panels) */
#include "jettison/atmosphere.h" /* step 2: the air (US Standard Atmosphere 1976, offsets) */
#include "jettison/helicopter.h" /* step 2: the helicopter in trim, and flown after a release */
#include "jettison/dynamics.h"   /* step 2: one rigid body in 6DoF, the integrator, free flight */
#include "jettison/trajectory.h" /* steps 2-3: the store relative to the helicopter */
#include "jettison/airflow.h"    /* step 2: rotor downwash and the fuselage's difference vector */
#include "jettison/store.h"      /* step 2: the store's aerodynamics, damping and ejectors */
#include "jettison/drop.h"      /* step 2: one flight state's trim, release and flight */
#include "jettison/mesh.h"   /* step 3: triangle meshes, their checks and mass properties */
#include "jettison/clearance.h" /* step 3: exact distance, margin and collision queries */
#include "jettison/envelope.h"  /* steps 2 and 3 over envelopes: the envelope file, its states */
#include "jettison/run.h"       /* running an envelope: threads, MPI, the database, export */
#include "jettison/run_data.h"  /* reading a run's records back: states, trajectories, meshes */
#include "jettison/uncertainty.h" /* the uncertainty of a case: its samples, their statistics */
#include "jettison/plots.h"  /* polar plots, envelope maps and state plots */
#include "jettison/gltf.h"   /* one state of a run as an animated glTF file */
#include "jettison/render.h" /* camera-matched renders of a run's state */
#include "jettison/report.h" /* the clearance report: one static HTML folder per run */
#include "jettison/example.h" /* the built-in example's geometry and case */

#endif
