"""The schema of every kind of parameter file the project reads: which keys, and what each holds.

Each loader checks its file against its schema before it computes anything
(:meth:`models.config.params.Params.check`), so an unknown or misspelt key, a quoted number, a boolean
or a list where one number belongs is refused with exit 2 and one line naming the file and
the dotted field (with "did you mean" for a near miss), instead of being ignored or coerced.

**To add a key** to a file, add one line to its schema below, with its entry (grammar in
:func:`models.config.params.check_table`): ``"Q:<SI unit>"`` for a quantity holding one number (the
unit written in the file may be any unit of that dimension, e.g. ``"Q:Pa"`` takes MPa and
N/mm^2), ``"Q:m:3"`` for a 3-vector, ``"Q:1:n"`` a list, ``"Q:N:n,2"`` a table of rows of two;
``"str"``, ``"str:a|b"``, ``"str[]"``, ``"bool"``, ``"int"``; a dict for a sub-table, ``"*"``
for tables of user-chosen names, :class:`~models.config.params.OneOf` for keys that depend on a kind.
``"open"`` marks a part whose loader validates it itself (or which is still being designed):
only the generic checks of quantities apply there. ``description`` and ``note`` strings are
allowed everywhere. A new road profile kind adds its keys to :data:`PROFILE_KINDS`; until it
does, its ``[profile]`` table gets the generic checks only.
"""

from __future__ import annotations

from models.config.params import OneOf

XYZ = "Q:m:3"

# -- road events (models/events/*.toml; models/road/events.py Event.load) ----------------------------
_GRID = {"length": "Q:m", "spacing": "Q:m", "position": "Q:m"}
PROFILE_KINDS: dict[str, dict] = {
    # sides: where a one-track profile lies across the road (models/road/profile.py SIDES)
    "step": {**_GRID, "height": "Q:m", "sides": "str:both|left|right"},
    "pothole": {**_GRID, "depth": "Q:m", "pothole_length": "Q:m", "sides": "str:both|left|right"},
    "sampled": {"x": "Q:m:n", "z": "Q:m:*", **_GRID, "sides": "str:both|left|right"},
    # models/road/speed_bump.py
    "speed_bump": {
        **_GRID,
        "height": "Q:m",
        "bump_length": "Q:m",
        "pitch": "Q:m",
        "count": "Q:1",
        "sides": "str:both|left|right",
    },
    "iso8608": {
        **_GRID,
        "class": "str",
        "taper": "Q:m",
        "n_min": "Q:1/m",
        "n_max": "Q:1/m",
        "track_spacing": "Q:m",
        "seed": "Q:1",
    },
    "pave": {
        **_GRID,
        "course_min": "Q:m",
        "course_max": "Q:m",
        "joint_min": "Q:m",
        "joint_max": "Q:m",
        "joint_depth": "Q:m",
        "height_sd": "Q:m",
        "height_limit": "Q:m",
        "crown": "Q:m",
        "seed": "Q:1",
    },
    # models/road/rpc3.py
    "rpc3": {
        "file": "str",
        "channel": "str",
        "left_channel": "str",
        "right_channel": "str",
        "position": "Q:m",
    },
    # models/road/wheel_forces.py (time_column and the units: a CSV's)
    "wheel_forces": {
        "file": "str",
        "channels": {c: "str" for c in ("Fx", "Fy", "Fz", "Mx", "My", "Mz")},
        "time_column": "str",
        "force_unit": "str",
        "moment_unit": "str",
    },
    # models/road/opencrg.py
    "opencrg": {
        "file": "str",
        "left_offset": "Q:m",
        "right_offset": "Q:m",
        "start": "Q:m",
        "position": "Q:m",
        "length": "Q:m",
        "spacing": "Q:m",
        "taper": "Q:m",
    },
}
# the driven manoeuvre (models/road/manoeuvre.py, which says what each key means)
_SPEED_CHANGE = {"start": "Q:s", "rise_time": "Q:s", "final_speed": "Q:m/s"}
MANOEUVRE_SPEED_KINDS: dict[str, dict] = {
    "constant": {},
    "braking": {**_SPEED_CHANGE, "deceleration": "Q:m/s^2"},
    "accelerating": {**_SPEED_CHANGE, "acceleration": "Q:m/s^2"},
    "reversing": {**_SPEED_CHANGE, "deceleration": "Q:m/s^2"},
}
MANOEUVRE_PATH_KINDS: dict[str, dict] = {
    "straight": {},
    "circle": {"radius": "Q:m", "direction": "str:left|right", "entry": "Q:m", "transition": "Q:m"},
    "lane-change": {
        "start": "Q:m",
        "offset": "Q:m",
        "length": "Q:m",
        "hold": "Q:m",
        "return_length": "Q:m",
    },
    "slalom": {"start": "Q:m", "pitch": "Q:m", "amplitude": "Q:m"},
}
EVENT = {
    "profile": OneOf("kind", PROFILE_KINDS),
    "traverse": {"speed": "Q:m/s", "duration": "Q:s", "tyre": "str:disc|point"},
    "manoeuvre": {
        "speed": OneOf("kind", MANOEUVRE_SPEED_KINDS),
        "path": OneOf("kind", MANOEUVRE_PATH_KINDS),
    },
}

# -- ISO 8608 road classes (models/iso8608.toml; models/road/random_profiles.py) -------------------------
ISO8608 = {
    "reference": {"n0": "Q:1/m", "w": "Q:1", "n_low": "Q:1/m", "n_high": "Q:1/m"},
    "classes": {"*": {"gd_n0": "Q:m^3", "lower": "Q:m^3", "upper": "Q:m^3"}},
}

# -- virtual strain gauges' placement bounds (models/gauges.toml; stages/gauge/spec.py) --------
GAUGES = {"placement": {"max_distance": "Q:m", "max_tilt": "Q:rad"}}

# -- mission profiles (models/missions/*.toml; stages/fatigue/mission.py) -----------------------
MISSION = {
    "distance": "Q:m",
    "events": {"*": {"count": "Q:1", "distance": "Q:m"}},
    # the verdict's target: distance and survival probability (stages/fatigue/mission.py Target)
    "target": {"distance": "Q:m", "survival_probability": "Q:1"},
}

# -- the scatter behind the life at a survival probability (models/survival.toml;
# stages/fatigue/survival.py)
SURVIVAL = {
    "loads": {"exceedance_probability": "Q:1"},
    "load_factor": {"tolerance": "Q:1", "candidates": "Q:1"},
}

# -- the lower arm's strength load cases (models/load_cases.toml; stages/static/strength.py)
LOAD_CASES = {
    "criteria": {
        "service": {"yield_safety": "Q:1"},
        "misuse": {
            "plastic_strain_share": "Q:1",
            "buckling_factor": "Q:1",
            "ball_joint_support": "Q:N/m",
        },
    },
    "cases": {
        "*": {
            "class": "str:service|misuse",
            "force": "Q:1:3",
            "height": "Q:m",
            "reaction": "str:bar|bump_stop|rebound_stop",
        }
    },
}

# -- materials (models/materials.toml; reduce's elastic constants, the fatigue stage's data) ----
MATERIALS = {
    "*": {
        "E": "Q:Pa",
        "nu": "Q:1",
        "rho": "Q:kg/m^3",
        # stress-life data (models/config/materials.py load_fatigue; support constants: FKM n_sigma(G))
        "fatigue": {
            "grade": "str",
            "ultimate_strength": "Q:Pa",
            "yield_strength": "Q:Pa",
            "elongation_at_fracture": "Q:1",
            "fatigue_strength": "Q:Pa",
            "knee_cycles": "Q:cycles",
            "basquin_slope": "Q:1",
            "mean_stress_sensitivity": "Q:1",
            "surface_factor": "Q:1",
            "size_factor": "Q:1",
            "allowable_damage_sum": "Q:1",
            "support_a_G": "Q:1",
            "support_b_G": "Q:Pa",
            # the FKM non-linear guideline's material group of the strain-life route's support
            # factor and survival factors (models/strain_life_estimates.toml; default steel)
            "fkm_group": "str:steel|aluminium_wrought",
        },
        # cyclic data of the strain-life route (models/config/materials.py load_strain_life)
        "strain_life": {
            "E": "Q:Pa",
            "K_prime": "Q:Pa",
            "n_prime": "Q:1",
            "sigma_f_prime": "Q:Pa",
            "epsilon_f_prime": "Q:1",
            "b": "Q:1",
            "c": "Q:1",
            "surface_factor": "Q:1",
            "allowable_damage_sum": "Q:1",
        },
    },
}

# -- run files (models/runs/*.toml; pipeline/plan.py load_run) ---------------------------------
# each [<stage>.options] key is a command-line option of that stage, checked against the
# stage's own arguments (pipeline/options/run_file.py)
RUN_STAGES = ("mesh", "reduce", "simulate", "stress", "rainflow", "fatigue")
RUN = {
    "vehicle": "str",
    "models": "str[]",
    "part": "str",
    "mesh_file": "str",
    "mission": "str",
    "events_dir": "str",
    # optional (pipeline/plan.py): another vehicle file than models/<vehicle>.toml, materials
    # file, the arm generator's geometry file (the mesh is then generated) and the file its
    # hardpoints come from, and "chain" (mesh to fatigue only, a campaign's case)
    "vehicle_file": "str",
    "materials": "str",
    "load_cases": "str",  # the arm's strength cases (default models/load_cases.toml)
    "arm_generator": "str",
    "arm_hardpoints": "str",
    "arm_design": "str",  # the arm's design record (ARM_DESIGN), for the report
    "scope": "str:full|chain",
    # a user's arm (pipeline/plan.py, stages/place.py): the parts file of its mesh step (its
    # interface selectors), and how its interfaces map onto the lower-arm hardpoints
    "parts_file": "str",
    "arm_placement": {
        "interfaces": {"*": "str"},
        "transform": "str:none|best-fit",
        "tolerance": "Q:m",
        "overlay": "bool",
    },
    **{stage: {"options": {"*": "scalar"}} for stage in RUN_STAGES},
}

# -- parts and their interface selectors (meshes/parts.toml; durability mesh --part) ------------
SELECTOR = OneOf(
    "shape",
    {
        "cylinder": {
            "centre": XYZ,
            "axis": "Q:1:3",
            "radius": "Q:m",
            "length": "Q:m",
            "tolerance": "Q:m",
        },
        "sphere": {"centre": XYZ, "radius": "Q:m"},
    },
)
# the shipped arm's design record (pipeline/stage_artifacts/arm_design.py): the design loop that
# found it, the constraints it met (the optimiser's --subject-to grammar), the one expected to
# bind and why; the geometry file and hardpoints give the arm's packaging (arm.damper_clearance)
ARM_DESIGN = {
    "study": "str",
    "objective": "str",  # what the loop minimised, with its bound ('arm.mass <= 6.0')
    "geometry": "str",
    "hardpoints": "str",
    "found": "str",
    "constraints": "str[]",
    "binding": "str",
    "why": "str",
}

PARTS = {
    "*": {
        "interfaces": "str",
        "material": "str",
        "density": "Q:kg/m^3",
        "mass": "Q:kg",
        "cad_volume": "Q:m^3",
        "selectors": {"*": SELECTOR},
    },
}

# -- vehicles (models/<vehicle>.toml; durability simulate --vehicle) ---------------------------
_SIMPLE_CORNER = {
    "wheel_mass": "Q:kg",
    "suspension_stiffness": "Q:N/m",
    "suspension_damping": "Q:N s/m",
    "tyre_stiffness": "Q:N/m",
    "tyre_damping": "Q:N s/m",
}
VEHICLE_SIMPLE = {
    "kind": "str",
    "models": "str[]",
    "event_station": "str",
    "gravity": "Q:m/s^2",
    "solver": {"step": "Q:s"},
    "tyre": {"rolling_radius": "Q:m"},
    "geometry": {"suspension_length": "Q:m"},
    "qvm": {"station": "str", "body_mass": "Q:kg", **_SIMPLE_CORNER},
    "fvm": {
        "body_mass": "Q:kg",
        "pitch_inertia": "Q:kg m^2",
        "roll_inertia": "Q:kg m^2",
        "yaw_inertia": "Q:kg m^2",
        "cg_to_front_axle": "Q:m",
        "cg_to_rear_axle": "Q:m",
        "half_track": "Q:m",
        "front": _SIMPLE_CORNER,
        "rear": _SIMPLE_CORNER,
    },
}
VEHICLE_CORNER = {
    "kind": "str",
    "models": "str[]",
    "event_station": "str",
    "gravity": "Q:m/s^2",
    "hardpoints": {"*": {"*": XYZ}},
    "torsion_bar": {
        "rate": "Q:N m/rad",
        "initial_twist": "Q:rad",
        "damping": "Q:N m s/rad",
    },
    # the force elements of the detailed corner (damper tables, bushings, stops) are being
    # extended by the corner's own loader, which checks them: generic checks only for now
    "damper": "open",
    "bump_stop": "open",
    "rebound_stop": "open",
    "bushings": "open",
    "tyre": OneOf(
        "model",
        {
            "point": {"stiffness": "Q:N/m", "damping": "Q:N s/m"},
            "radial-spring": {
                "vertical_rate": "Q:N/m",
                "damping": "Q:N s/m",
                "half_angle": "Q:rad",
                "spacing": "Q:rad",
                # the slip tyre's Magic Formula (.tir, relative to models/; models/vehicle/wheel.py)
                "property_file": {"file": "str", "source": "str"},
            },
        },
    ),
    # the spinning wheel (models/vehicle/wheel.py)
    "wheel": {
        "mass": "Q:kg",
        "spin_inertia": "Q:kg m^2",
        "transverse_inertia": "Q:kg m^2",
        "brake_lock_speed": "Q:1/s",
        "drive": "str:driveshaft|none",
    },
    "tie_rod_rubber": "open",
    # the full vehicle's front axle (models/vehicle/front_axle.py)
    "steering": {"rack_ratio": "Q:m/rad", "overall_ratio": "Q:1", "rack_mass": "Q:kg"},
    "anti_roll_bar": {
        "rate": "Q:N m/rad",
        "pivot": XYZ,
        "arm_end": XYZ,
        "link_point": XYZ,
        "mass": "Q:kg",
    },
    "parts": {"check_tolerance": "Q:1", "*": "Q:kg"},
    "arm": {
        "mesh": "str",
        "generator": "str",  # the arm's geometry file (meshes/generate.py), instead of a mesh
        "material": "str",
        "modes": "Q:1",
        "damping_ratio": "Q:1",
    },
    "body": {
        "qvm": {"mass": "Q:kg"},
        "fvm": {
            "mass": "Q:kg",
            "front_axle_load": "Q:kg",
            "wheelbase": "Q:m",
            "rear_half_track": "Q:m",
            "cg_height": "Q:m",
            "radius_of_gyration_pitch": "Q:m",
            "radius_of_gyration_roll": "Q:m",
            "radius_of_gyration_yaw": "Q:m",
            "body_point_height": "Q:m",
        },
    },
    "simple_corner": {
        "wheel_mass": "Q:kg",
        "spring_stiffness": "Q:N/m",
        "tyre_stiffness": "Q:N/m",
        "spring_damping": "Q:N s/m",
        "tyre_damping": "Q:N s/m",
        "wheel_radius": "Q:m",
    },
    # the full vehicle's twist-beam rear axle (models/vehicle/rear_axle.py)
    "rear_axle": {
        "spring_rate": "Q:N/m",
        "twist_rate": "Q:N m/rad",
        "joint_rate": "Q:N/m",
        "joint_rotation_rate": "Q:N m/rad",
        "joint_damping_time": "Q:s",
        "hardpoints": {"*": XYZ},
        "arm": {"mass": "Q:kg", "centre_of_mass": XYZ, "inertia": "Q:kg m^2:3"},
        "beam": {"mass": "Q:kg", "length": "Q:m"},
        "bushing": {
            "longitudinal": "Q:N/m",
            "vertical": "Q:N/m",
            "lateral": "Q:N/m",
            "conical": "Q:N m/rad",
            "torsional": "Q:N m/rad",
            "damping_time": "Q:s",
        },
        "damper": "open",  # checked by the damper's loader (models/vehicle/corner_rates.py)
        "bump_stop": "open",
        "rebound_stop": "open",
    },
    "solver": {"step": "Q:s"},
    # the full vehicle's driver (models/vehicle/driver.py)
    "driver": {
        "preview_time": "Q:s",
        "preview_gain": "Q:rad/m",
        "steer_integral_time": "Q:s",
        "understeer_gradient": "Q:rad s^2/m",
        "speed_gain": "Q:1/s",
        "speed_integral_time": "Q:s",
        "steering_lag": "Q:s",  # the full vehicle's (models/vehicle/full_vehicle.py)
        "pedal_lag": "Q:s",  # the full vehicle's (models/vehicle/full_vehicle.py)
    },
    "brakes": {"front_share": "Q:1"},
    "powertrain": {
        "engine_torque": "Q:N m",
        "gear_ratio": "Q:1",
        "final_drive": "Q:1",
        "efficiency": "Q:1",
    },
}
VEHICLES = {"simple": VEHICLE_SIMPLE, "corner": VEHICLE_CORNER}
VEHICLE = OneOf("kind", VEHICLES)

# -- the geometry generator's inputs (meshes/*.toml; meshes/generate.py) -----------------------
LOWER_ARM_GEOMETRY = {
    "section": {
        k: "Q:m"
        for k in (
            "thickness",
            "web",
            "rib",
            "leg",
            "notch_apex",
            "notch_round",
            "pocket_round",
            "boss_fillet",
            "pocket_fillet",
            "outline_eye",
            "outline_ball_joint",
            "boss_clearance",
        )
    },
    "front_bushing": {"bore": "Q:m", "outer": "Q:m", "length": "Q:m"},
    "rear_bushing": {"bore": "Q:m", "outer": "Q:m", "length": "Q:m"},
    "ball_joint": {"bore": "Q:m", "outer": "Q:m", "height": "Q:m"},
    # overrun (optional, the I-section family): the bore's run past each end of the boss
    # land_margin (optional, the I-section family): the land round the boss
    "damper_mount": {
        "bore": "Q:m",
        "outer": "Q:m",
        "length": "Q:m",
        "overrun": "Q:m",
        "land_margin": "Q:m",
        "relief": "Q:m",  # optional (I-section): the bore's spherical reliefs at the ends
    },
    # land_fillet (optional, I-section): the radius where the pad's land meets the front leg
    "bumpstop_pad": {"diameter": "Q:m", "land_fillet": "Q:m"},
    "mesh": {"size": "Q:m", "min_jacobian_ratio": "Q:1"},
    "refinement": {
        "spots": "Q:m:n,3",
        "radius": "Q:m",
        "grow": "Q:m",
        "size_ratio": "Q:1",
        # optional: one size ratio per spot (meshes/refine.py spot_sizes)
        "spot_size_ratios": "Q:1:n",
        "spot_ball_radii": "Q:m:n",  # optional: a ball at each spot's size (meshes/refine.py)
        # optional: thin walls' own sizes (meshes/refine.py thin_walls)
        "bore_size": "Q:m",
        "flange_size_ratio": "Q:1",
        "wall_grow": "Q:m",
    },
    # the generator's second family (meshes/i_section.py): family = "i_section" and this table
    "family": "str:h_plate|i_section",
    # optional: the arm's material in models/materials.toml (meshes/parts.toml's; default steel)
    "material": "str",
    "i_section": {
        k: "Q:m"
        for k in (
            "height",
            "flange",
            "flange_thickness",
            "web",
            "root",
            "bridge_flange",
            "leg_height",
            "rear_flange",
            "rear_flange_thickness",
            "groove_taper",
            "pad_groove_clearance",
            "rear_groove_taper",
            "bridge_groove_clearance",
            "mount_drop",
        )
    },
}
_RIGID = {"stl_size": "Q:m", "mass": "Q:kg"}
RIGID_PARTS_GEOMETRY = {
    "upper_arm": {
        **_RIGID,
        **{
            k: "Q:m"
            for k in (
                "eye_outer",
                "eye_bore",
                "eye_length",
                "ball_joint_outer",
                "ball_joint_bore",
                "ball_joint_height",
            )
        },
    },
    "tie_rod": {**_RIGID, "end_radius": "Q:m"},
    "hub": {
        **_RIGID,
        **{
            k: "Q:m"
            for k in (
                "tyre_radius",
                "rim_radius",
                "tyre_width",
                "tread",
                "sidewall",
                "disc",
                "disc_offset",
                "hub_radius",
                "hub_length",
                "brake_radius",
                "brake_thickness",
                "brake_offset",
                "knuckle_radius",
            )
        },
    },
}
