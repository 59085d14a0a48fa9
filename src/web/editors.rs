//! The input panel: presets and comparisons, the main parameters, grouped editors for every
//! scenario field (number boxes with units, sliders for the main ones, choices), the soil table,
//! uploads, and saving/loading the scenario as a JSON file. Validation messages from
//! `Scenario::validate()` appear next to the field they name.

use super::chart::Chart;
use super::dom;
use super::fields::{field_message, format_number, groups, main_fields, not_a_number, parse_number, path_matches, Field, Group};
use super::io::{read_profile_points, LengthUnit};
use crate::geometry::{simpack, slices};
use crate::scenario::uploads;
use super::state::AppState;
use crate::plots::ChartKind;
use crate::scenario::{
    presets, BallastPlacement, DiscreteSource, FlatShape, CrossingDesign, CrossingGeometry, CarBody, ContactModel, GroundCoupling, GroundVehicle, HertzLaw,
    RailReceptanceSource, RampShape, Bs6472Place, DinArea, FtaCategory, FtaEvents, RunningDirection, Scenario, SlicedCrossing, SoilBase, SoilLayer, VehicleDofs, ReceiverSide, VelocityReference, WheelProfile,
};
use leptos::prelude::*;
use std::collections::HashMap;
use wasm_bindgen::JsCast;

fn dom_id(path: &str) -> String {
    format!("f-{}", path.replace(['.', '[', ']'], "-"))
}

/// Delay after the last keystroke in a number box before its value is committed [ms].
pub const TYPING_PAUSE_MS: u64 = 700;

/// One number: label with unit, a text box (accepts a decimal comma; commits on Enter, on leaving
/// the box, or after a short pause in typing), a slider for the main parameters, an "auto" switch
/// for optional values, and its validation messages (named by the label, in the unit shown).
#[component]
pub fn NumberField(field: Field) -> impl IntoView {
    let state = expect_context::<AppState>();
    let f = field;
    let display = move || state.scenario.with(|s| (f.get)(s)).map(|v| v * f.factor);
    let bad_text = RwSignal::new(None::<String>);
    let typing = StoredValue::new(0u64);
    let errors = move || {
        state.errors.with(|e| {
            e.iter().filter(|e| path_matches(f.path, &e.path)).map(|e| field_message(f.label, f.unit, f.factor, &e.reason)).collect::<Vec<_>>()
        })
    };
    let id = dom_id(f.path);
    let commit = move |text: String| match parse_number(&text) {
        Some(v) if v.is_finite() => {
            bad_text.set(None);
            let v = if f.integer { v.round() } else { v };
            if display() != Some(v) {
                state.commit(|s| (f.set)(s, v / f.factor));
            }
        }
        _ => bad_text.set(Some(text)),
    };
    // A pause in typing commits what is typed, unless it is still half a number ("1.", "2e").
    let on_typing = move |text: String| {
        typing.update_value(|n| *n += 1);
        let n = typing.get_value();
        set_timeout(
            move || {
                let t = text.trim();
                let unfinished = t.is_empty() || t.ends_with(['.', ',', 'e', 'E', '-', '+']);
                // The field may be gone by now (a Building card's editors unmount with the building).
                if typing.try_get_value() == Some(n) && !unfinished {
                    commit(text);
                }
            },
            std::time::Duration::from_millis(TYPING_PAUSE_MS),
        );
    };
    let is_auto = move || f.auto.is_some() && display().is_none();
    let unit = if f.unit.is_empty() { String::new() } else { format!("[{}]", f.unit) };
    let testid = format!("field-{}", f.path);
    let slider_testid = format!("slider-{}", f.path);
    view! {
        <div class="field" class:invalid=move || !errors().is_empty() || bad_text.with(|b| b.is_some()) title=f.help>
            <label for=id.clone()>{f.label}" "<span class="unit">{unit}</span></label>
            <div class="inputs">
                {f.slider.then(|| view! {
                    <input type="range" min=f.min max=f.max step=f.step aria-label=format!("{} slider", f.label)
                        data-testid=slider_testid.clone()
                        prop:value=move || display().map(|v| v.clamp(f.min, f.max).to_string()).unwrap_or_default()
                        on:input=move |ev| {
                            if let Some(v) = parse_number(&event_target_value(&ev)) {
                                bad_text.set(None);
                                state.edit(|s| (f.set)(s, v / f.factor));
                            }
                        }/>
                })}
                <input type="text" inputmode="decimal" id=id.clone() class="num" data-testid=testid
                    aria-invalid=move || (!errors().is_empty()).to_string()
                    prop:value=move || bad_text.get().unwrap_or_else(|| display().map(format_number).unwrap_or_default())
                    disabled=is_auto
                    on:input=move |ev| on_typing(event_target_value(&ev))
                    on:change=move |ev| {
                        typing.update_value(|n| *n += 1);
                        commit(event_target_value(&ev))
                    }/>
                {f.auto.map(|(label, to_auto, start)| view! {
                    <label class="auto">
                        <input type="checkbox" prop:checked=is_auto
                            on:change=move |ev| {
                                let on = event_target_checked(&ev);
                                bad_text.set(None);
                                state.commit(|s| if on { to_auto(s) } else { (f.set)(s, start) });
                            }/>
                        {format!("auto ({label})")}
                    </label>
                })}
            </div>
            <FieldErrors errors=Signal::derive(move || {
                match bad_text.get() {
                    // Text that is not a number: only that is said (the older messages are about the kept value).
                    Some(t) => vec![not_a_number(f.label, &t)],
                    None => errors(),
                }
            })/>
        </div>
    }
}

/// Validation messages under a field.
#[component]
pub(super) fn FieldErrors(errors: Signal<Vec<String>>) -> impl IntoView {
    view! {
        <Show when=move || errors.with(|e| !e.is_empty())>
            <ul class="errors" role="alert">
                {move || errors.get().into_iter().map(|e| view! { <li>{e}</li> }).collect_view()}
            </ul>
        </Show>
    }
}

/// A choice among named options (an enum of the scenario).
#[derive(Clone, Copy)]
pub(super) struct Choice {
    pub(super) path: &'static str,
    pub(super) label: &'static str,
    pub(super) options: &'static [(&'static str, &'static str)],
    pub(super) get: fn(&Scenario) -> &'static str,
    pub(super) set: fn(&mut Scenario, &str),
}

impl Choice {
    /// The label of the option the scenario holds (its value when no option matches).
    pub(super) fn current_label(&self, s: &Scenario) -> &'static str {
        let v = (self.get)(s);
        self.options.iter().find(|o| o.0 == v).map_or(v, |o| o.1)
    }
}

/// A [`Choice`] for a plain enum field `s.<field>` of type `$ty`: one (variant, value, label) per option.
macro_rules! enum_choice {
    ($name:ident, $path:literal, $label:literal, $($field:ident).+, $ty:ident { $($variant:ident => $value:literal, $text:literal),+ $(,)? }) => {
        pub(super) const $name: Choice = Choice {
            path: $path,
            label: $label,
            options: &[$(($value, $text)),+],
            get: |s| match s.$($field).+ {
                $($ty::$variant => $value),+
            },
            set: |s, v| {
                let field = &mut s.$($field).+;
                $(if v == $value {
                    *field = $ty::$variant;
                })+
            },
        };
    };
}

/// Keeps a `<select>` showing `value`: the `selected` attributes alone go stale in the page once
/// the user has picked an option by hand.
pub fn sync_select(node: NodeRef<leptos::html::Select>, value: impl Fn() -> String + 'static) {
    Effect::new(move |_| {
        let v = value();
        if let Some(el) = node.get() {
            if el.value() != v {
                el.set_value(&v);
            }
        }
    });
}

#[component]
pub(super) fn ChoiceField(choice: Choice) -> impl IntoView {
    let state = expect_context::<AppState>();
    let c = choice;
    let errors = move || {
        state.errors.with(|e| e.iter().filter(|e| path_matches(c.path, &e.path)).map(|e| field_message(c.label, "", 1.0, &e.reason)).collect::<Vec<_>>())
    };
    let id = dom_id(c.path);
    let node = NodeRef::<leptos::html::Select>::new();
    sync_select(node, move || state.scenario.with(|s| (c.get)(s).to_string()));
    view! {
        <div class="field choice" class:invalid=move || !errors().is_empty()>
            <label for=id.clone()>{c.label}</label>
            <div class="inputs">
                <select id=id data-testid=format!("field-{}", c.path) node_ref=node
                    on:change=move |ev| {
                        let v = event_target_value(&ev);
                        state.commit(|s| (c.set)(s, &v));
                    }>
                    {c.options.iter().map(|(value, label)| {
                        let value = *value;
                        view! { <option value=value selected=move || state.scenario.with(|s| (c.get)(s) == value)>{*label}</option> }
                    }).collect_view()}
                </select>
            </div>
            <FieldErrors errors=Signal::derive(errors)/>
        </div>
    }
}

const WHEEL_PROFILE: Choice = Choice {
    path: "wheel.profile",
    label: "Wheel profile",
    options: &[("s1002", "New S1002"), ("hollow_worn", "S1002, hollow-worn"), ("measured", "Measured points (upload)")],
    get: |s| match s.wheel.profile {
        WheelProfile::S1002 => "s1002",
        WheelProfile::HollowWorn { .. } => "hollow_worn",
        WheelProfile::Measured { .. } => "measured",
    },
    set: |s, v| {
        s.wheel.profile = match v {
            "hollow_worn" => WheelProfile::HollowWorn { depth: 0.002, width: 0.06, centre: 0.005 },
            "measured" => WheelProfile::Measured { points: vec![] },
            _ => WheelProfile::S1002,
        }
    },
};

enum_choice!(RUNNING_DIRECTION, "crossing.running_direction", "Running direction", crossing.running_direction, RunningDirection {
    Facing => "facing", "Facing (wing rail → nose)",
    Trailing => "trailing", "Trailing (nose → wing rail)",
});

const CROSSING_KIND: Choice = Choice {
    path: "crossing.geometry",
    label: "Crossing geometry",
    options: &[("design", "Parametric design"), ("slices", "Imported slices (upload)")],
    get: |s| match s.crossing.geometry {
        CrossingGeometry::Design(_) => "design",
        CrossingGeometry::Slices(_) => "slices",
    },
    set: |s, v| {
        s.crossing.geometry = if v == "slices" {
            CrossingGeometry::Slices(SlicedCrossing::default())
        } else {
            CrossingGeometry::Design(CrossingDesign::default())
        }
    },
};

const RAMP_SHAPE: Choice = Choice {
    path: "crossing.geometry.nose_ramp_shape",
    label: "Nose ramp shape",
    options: &[("linear", "Linear"), ("cosine", "Cosine")],
    get: |s| match &s.crossing.geometry {
        CrossingGeometry::Design(d) if d.nose_ramp_shape == RampShape::Cosine => "cosine",
        _ => "linear",
    },
    set: |s, v| {
        if let CrossingGeometry::Design(d) = &mut s.crossing.geometry {
            d.nose_ramp_shape = if v == "cosine" { RampShape::Cosine } else { RampShape::Linear };
        }
    },
};

enum_choice!(SOURCE, "excitation.discrete", "Source", excitation.discrete, DiscreteSource {
    Crossing => "crossing", "Crossing",
    WheelFlat => "wheel_flat", "Wheel flat (leading wheelset)",
    RailJoint => "rail_joint", "Rail joint on plain rail",
});

enum_choice!(FLAT_SHAPE, "excitation.wheel_flat.shape", "Flat shape", excitation.wheel_flat.shape, FlatShape {
    New => "new", "New (a chord)",
    Rounded => "rounded", "Rounded (worn)",
});

enum_choice!(BALLAST_PLACEMENT, "track.vi_rail.ballast_placement", "Ballast springs act", track.vi_rail.ballast_placement, BallastPlacement {
    UnderEachRail => "under_each_rail", "Under each rail seat (recommended)",
    SleeperCentre => "sleeper_centre", "At the sleeper centre",
});

enum_choice!(GROUND_COUPLING, "track.motiv.ground_coupling", "Track–ground coupling", track.motiv.ground_coupling, GroundCoupling {
    Centreline => "centreline", "On the centre line (Sheng et al.)",
    WidthAveraged => "width_averaged", "Averaged over the width",
});

enum_choice!(VEHICLE_DOFS, "numerics.dynamics.vehicle_dofs", "Vehicle, stage 1", numerics.dynamics.vehicle_dofs, VehicleDofs {
    Full17 => "full17", "17 DOF (with roll)",
    Bounce14 => "bounce14", "14 DOF (no body, bogie roll)",
});

enum_choice!(CAR_BODY, "numerics.dynamics.car_body", "Car body, stage 1", numerics.dynamics.car_body, CarBody {
    Free => "free", "Free on its suspension",
    Fixed => "fixed", "Held fixed (> 10 Hz)",
});

enum_choice!(GROUND_VEHICLE, "numerics.ground.vehicle", "Vehicle, stage 3", numerics.ground.vehicle, GroundVehicle {
    Bounce14 => "bounce14", "14 DOF (seed)",
    Full17 => "full17", "17 DOF (with roll)",
    FreeWheelsets => "free_wheelsets", "Wheelsets only (> 10 Hz)",
});

enum_choice!(RAIL_RECEPTANCE, "numerics.roughness.rail_receptance", "R_R of eq. (1)", numerics.roughness.rail_receptance, RailReceptanceSource {
    MovingTrack => "moving_track", "Moving track of stage 1 (seed)",
    GroundModel => "ground_model", "Track on the ground (Fig. 3c)",
});

enum_choice!(CONTACT_MODEL, "contact.model", "Contact force law (stage 1)", contact.model, ContactModel {
    Hertz => "hertz", "Hertz, F = C_H δ^1.5, with loss of contact",
    Linearised => "linearised", "Linearised spring k_H δ, with loss of contact",
});

const HERTZ_LAW: Choice = Choice {
    path: "contact.law",
    label: "Hertz constant from",
    options: &[
        ("radii", "Wheel radius and fixed transverse radii"),
        ("local_radii", "Local radii along the crossing"),
        ("constant", "A given constant"),
    ],
    get: |s| match s.contact.law {
        HertzLaw::Radii { .. } => "radii",
        HertzLaw::LocalRadii => "local_radii",
        HertzLaw::Constant { .. } => "constant",
    },
    set: |s, v| {
        s.contact.law = match v {
            "local_radii" => HertzLaw::LocalRadii,
            "constant" => HertzLaw::Constant { hertz_constant: 8.7e10 },
            _ => HertzLaw::default(),
        }
    },
};

enum_choice!(RECEIVER_SIDE, "receiver.side", "Side of the track", receiver.side, ReceiverSide {
    CrossingRail => "crossing_rail", "Crossing-rail side (wing rail and nose)",
    PlainRail => "plain_rail", "Plain-rail side (opposite)",
});

enum_choice!(VELOCITY_REFERENCE, "receiver.velocity_reference", "Level reference", receiver.velocity_reference, VelocityReference {
    Iso => "iso", "dB re 1e-9 m/s (ISO 1683)",
    Din => "din", "dB re 5e-8 m/s (DIN 45669)",
    Vdb => "vdb", "VdB re 1 µin/s (US FTA)",
});

const SOIL_BASE: Choice = Choice {
    path: "soil_base",
    label: "Below the last layer",
    options: &[("halfspace", "The last layer is a halfspace"), ("rigid", "Rigid bedrock under the last layer")],
    get: |s| match s.soil_base {
        SoilBase::Halfspace => "halfspace",
        SoilBase::Rigid => "rigid",
    },
    set: |s, v| {
        let rigid = v == "rigid";
        s.soil_base = if rigid { SoilBase::Rigid } else { SoilBase::Halfspace };
        if let Some(last) = s.soil.last_mut() {
            last.thickness = if rigid { Some(last.thickness.unwrap_or(10.0)) } else { None };
        }
    },
};

enum_choice!(FTA_CATEGORY, "assessment.fta_category", "FTA land use", assessment.fta_category, FtaCategory {
    Category1 => "category1", "Category 1: vibration-sensitive operations",
    Category2 => "category2", "Category 2: residences, where people sleep",
    Category3 => "category3", "Category 3: institutional, daytime use",
    ConcertHall => "concert_hall", "Concert hall (Table 6-4)",
    TvStudio => "tv_studio", "TV studio (Table 6-4)",
    RecordingStudio => "recording_studio", "Recording studio (Table 6-4)",
    Auditorium => "auditorium", "Auditorium (Table 6-4)",
    Theater => "theater", "Theater (Table 6-4)",
});

enum_choice!(FTA_EVENTS, "assessment.fta_events", "FTA event frequency", assessment.fta_events, FtaEvents {
    FromPassages => "from_passages", "From the passages (> 70 frequent, 30–70 occasional)",
    Frequent => "frequent", "Frequent (more than 70 a day)",
    Occasional => "occasional", "Occasional (30 to 70 a day)",
    Infrequent => "infrequent", "Infrequent (fewer than 30 a day)",
});

enum_choice!(DIN_AREA, "assessment.din_area", "DIN 4150-2 area", assessment.din_area, DinArea {
    Industrial => "industrial", "Row 1: industrial",
    Commercial => "commercial", "Row 2: commercial",
    Mixed => "mixed", "Row 3: core, village, mixed",
    Residential => "residential", "Row 4: residential",
    Special => "special", "Row 5: specially protected (hospitals)",
});

enum_choice!(BS6472_PLACE, "assessment.bs6472_place", "BS 6472 / ISO 2631-2 place", assessment.bs6472_place, Bs6472Place {
    Residential => "residential", "Residential",
    Office => "office", "Office",
    Workshop => "workshop", "Workshop",
});

/// A yes/no choice for one of the standards that give verdicts.
macro_rules! standard_choice {
    ($name:ident, $path:literal, $label:literal, $field:ident) => {
        pub(super) const $name: Choice = Choice {
            path: $path,
            label: $label,
            options: &[("yes", "Give verdicts"), ("no", "Metric only")],
            get: |s| if s.assessment.standards.$field { "yes" } else { "no" },
            set: |s, v| s.assessment.standards.$field = v == "yes",
        };
    };
}
standard_choice!(STD_FTA, "assessment.standards.fta", "FTA 2018", fta);
standard_choice!(STD_ISO, "assessment.standards.iso_2631_2", "ISO 2631-2", iso_2631_2);
standard_choice!(STD_BS, "assessment.standards.bs_6472_1", "BS 6472-1", bs_6472_1);
standard_choice!(STD_DIN, "assessment.standards.din_4150_2", "DIN 4150-2", din_4150_2);
standard_choice!(STD_DAMAGE, "assessment.standards.damage", "DIN 4150-3 / BS 7385-2 (damage)", damage);

/// The files of a file input, read as text: (name, text).
pub(super) async fn read_files(input: &web_sys::HtmlInputElement) -> Result<Vec<(String, String)>, String> {
    let Some(list) = input.files() else { return Ok(vec![]) };
    let mut out = vec![];
    for i in 0..list.length() {
        if let Some(f) = list.get(i) {
            if f.size() > 64.0 * 1024.0 * 1024.0 {
                return Err(format!("{} is larger than 64 MB", f.name()));
            }
            out.push((f.name(), dom::read_file(&f).await?));
        }
    }
    Ok(out)
}

pub(super) fn input_of(ev: &leptos::ev::Event) -> Option<web_sys::HtmlInputElement> {
    ev.target().and_then(|t| t.dyn_into::<web_sys::HtmlInputElement>().ok())
}

/// What an upload read, shown before it runs: a summary, plausibility notes, and the buttons to
/// use it or discard it.
#[component]
fn UploadPreview(
    summary: String,
    notes: Vec<String>,
    what: &'static str,
    on_use: impl Fn() + Copy + Send + Sync + 'static,
    on_discard: impl Fn() + Copy + Send + Sync + 'static,
) -> impl IntoView {
    view! {
        <div class="upload-preview" data-testid=format!("{what}-preview")>
            <p class="note">"Read: "{summary}</p>
            {(!notes.is_empty()).then(|| view! {
                <ul class="findings">{notes.into_iter().map(|n| view! { <li data-testid=format!("{what}-finding")>{n}</li> }).collect_view()}</ul>
            })}
            <div class="row-actions">
                <button type="button" data-testid=format!("{what}-use") on:click=move |_| on_use()>"Use it"</button>
                " "
                <button type="button" class="small" data-testid=format!("{what}-discard") on:click=move |_| on_discard()>"Discard"</button>
            </div>
        </div>
    }
}

/// Upload of measured wheel points: plain two-column text (y, z per line, mm or m) or a SIMPACK
/// `.prw` wheel file (read by the geometry module, with its taping-line position). What was read
/// is shown first; it runs once the user says "Use it".
#[component]
fn WheelUpload() -> impl IntoView {
    let state = expect_context::<AppState>();
    let error = RwSignal::new(None::<String>);
    let pending = RwSignal::new(None::<(WheelProfile, String, Vec<String>)>);
    let unit = RwSignal::new("guess".to_string());
    let flip = RwSignal::new(false);
    let taping_mm = RwSignal::new(0.0f64);
    let on_file = move |ev: leptos::ev::Event| {
        let Some(input) = input_of(&ev) else { return };
        leptos::task::spawn_local(async move {
            let files = read_files(&input).await;
            let r = files.and_then(|files| {
                let (name, text) = files.into_iter().next().ok_or("no file chosen")?;
                if name.to_lowercase().ends_with(".prw") || text.contains("point.begin") {
                    let imported = simpack::wheel_from_prw(&text, taping_mm.get_untracked() * 1e-3).map_err(|e| e.reason)?;
                    let mut note = "read as a SIMPACK .prw wheel".to_string();
                    for m in imported.notes {
                        note.push_str("; ");
                        note.push_str(&m);
                    }
                    return Ok((imported.value, note));
                }
                let u = match unit.get_untracked().as_str() {
                    "mm" => LengthUnit::Millimetre,
                    "m" => LengthUnit::Metre,
                    _ => LengthUnit::Guess,
                };
                let p = read_profile_points(&text, u, flip.get_untracked())?;
                Ok((WheelProfile::Measured { points: p.points }, p.note))
            });
            match r {
                Ok((profile, how)) => {
                    error.set(None);
                    let points = match &profile {
                        WheelProfile::Measured { points } => points.clone(),
                        _ => vec![],
                    };
                    let (summary, notes) = uploads::describe_points(&points, "wheel", true);
                    pending.set(Some((profile, format!("{summary} ({how})"), notes)));
                }
                Err(e) => {
                    pending.set(None);
                    error.set(Some(format!("Wheel points: {e}")));
                }
            }
            input.set_value("");
        });
    };
    let use_it = move || {
        if let Some((profile, _, _)) = pending.get_untracked() {
            pending.set(None);
            state.commit(|s| s.wheel.profile = profile);
        }
    };
    let in_use = move || {
        state.scenario.with(|s| match &s.wheel.profile {
            WheelProfile::Measured { points } if !points.is_empty() => Some(uploads::describe_points(points, "wheel", true).0),
            _ => None,
        })
    };
    view! {
        <div class="upload">
            <label class="file">
                "Upload a measured wheel: y, z per line (text), or a SIMPACK .prw file"
                <input type="file" accept=".txt,.csv,.dat,.prw" on:change=on_file data-testid="upload-wheel"/>
            </label>
            <div class="upload-options">
                <label>"text units "<select on:change=move |ev| unit.set(event_target_value(&ev))>
                    <option value="guess">"guess (m if all |v| ≤ 1)"</option>
                    <option value="mm">"mm"</option>
                    <option value="m">"m"</option>
                </select></label>
                <label><input type="checkbox" on:change=move |ev| flip.set(event_target_checked(&ev))/>" z positive down"</label>
                <label title="y of the taping line in the .prw file: 0 when the file is referenced to it, 70 mm when its y starts at the flange back">
                    ".prw taping line y [mm] "
                    <input type="text" inputmode="decimal" class="num short" prop:value=move || format_number(taping_mm.get())
                        on:change=move |ev| if let Some(v) = parse_number(&event_target_value(&ev)) { taping_mm.set(v) }/>
                </label>
            </div>
            {move || pending.get().map(|(_, summary, notes)| view! {
                <UploadPreview summary=summary notes=notes what="wheel" on_use=use_it on_discard=move || pending.set(None)/>
            })}
            {move || (pending.with(|p| p.is_none())).then(in_use).flatten().map(|t| view! { <p class="note" data-testid="wheel-in-use">"In use: "{t}</p> })}
            {move || error.get().map(|e| view! { <p class="errors" role="alert">{e}</p> })}
        </div>
    }
}

/// Upload of a sliced crossing: a CONTACT `.slcs` file and all its slice files at once. What was
/// read is shown first; it runs once the user says "Use it".
#[component]
fn SlicesUpload() -> impl IntoView {
    let state = expect_context::<AppState>();
    let error = RwSignal::new(None::<String>);
    let pending = RwSignal::new(None::<(SlicedCrossing, String, Vec<String>)>);
    let on_files = move |ev: leptos::ev::Event| {
        let Some(input) = input_of(&ev) else { return };
        leptos::task::spawn_local(async move {
            let r = read_files(&input).await.and_then(|files| {
                let (slcs, others): (Vec<_>, Vec<_>) = files.into_iter().partition(|(n, _)| n.to_lowercase().ends_with(".slcs"));
                let (_, slcs) = slcs.into_iter().next().ok_or("choose the .slcs file together with its slice files")?;
                // Slice files are matched on their file name (the .slcs may name them with a folder).
                let map: HashMap<String, String> = others.into_iter().collect();
                let base = |p: &str| p.rsplit(['/', '\\']).next().unwrap_or(p).to_string();
                let mut lookup = |name: &str| {
                    map.get(&base(name)).cloned().ok_or_else(|| format!("not among the chosen files (select {} too)", base(name)))
                };
                let imported = slices::parse_slcs(&slcs, slices::SliceUnits::Auto, &mut lookup).map_err(|e| e.reason)?;
                let s = &imported.value;
                let all: Vec<[f64; 2]> = s.slices.iter().flatten().copied().collect();
                let (points, mut notes) = uploads::describe_points(&all, "crossing slices", false);
                let summary = match (s.positions.first(), s.positions.last()) {
                    (Some(a), Some(b)) => format!("{} slices at x = {} … {} m; {points}", s.positions.len(), format_number(*a), format_number(*b)),
                    _ => "no slices".to_string(),
                };
                notes.extend(imported.notes.iter().take(3).cloned());
                Ok((imported.value, summary, notes))
            });
            match r {
                Ok(p) => {
                    error.set(None);
                    pending.set(Some(p));
                }
                Err(e) => {
                    pending.set(None);
                    error.set(Some(format!("Sliced crossing: {e}")));
                }
            }
            input.set_value("");
        });
    };
    let use_it = move || {
        if let Some((sliced, _, _)) = pending.get_untracked() {
            pending.set(None);
            state.commit(|s| s.crossing.geometry = CrossingGeometry::Slices(sliced));
        }
    };
    view! {
        <div class="upload">
            <label class="file">
                "Upload a sliced crossing (.slcs + slice files) "
                <input type="file" multiple accept=".slcs,.txt,.prr,.dat" on:change=on_files data-testid="upload-slices"/>
            </label>
            {move || pending.get().map(|(_, summary, notes)| view! {
                <UploadPreview summary=summary notes=notes what="slices" on_use=use_it on_discard=move || pending.set(None)/>
            })}
            {move || error.get().map(|e| view! { <p class="errors" role="alert">{e}</p> })}
        </div>
    }
}

/// How an upload was read (`{what}-read`), or why it was refused (`{what}-read-error`).
#[component]
pub(super) fn ReadNote(read: RwSignal<Option<Result<String, String>>>, what: &'static str) -> impl IntoView {
    move || {
        read.get().map(|r| match r {
            Ok(t) => view! { <p class="note" data-testid=format!("{what}-read")>{t}</p> }.into_any(),
            Err(e) => view! { <p class="errors" role="alert" data-testid=format!("{what}-read-error")>{e}</p> }.into_any(),
        })
    }
}

/// Upload of a contact-force history (CSV `t [s], F [N]`) used in place of stage 1: how the file
/// was read, its key numbers, and plausibility findings with one-click fixes.
#[component]
fn ForceUpload() -> impl IntoView {
    let state = expect_context::<AppState>();
    let read = RwSignal::new(None::<Result<String, String>>);
    let errors = move || {
        state.errors.with(|e| e.iter().filter(|e| path_matches("imported_force", &e.path)).map(|e| format!("Force history: {}", e.reason)).collect::<Vec<_>>())
    };
    let on_file = move |ev: leptos::ev::Event| {
        let Some(input) = input_of(&ev) else { return };
        leptos::task::spawn_local(async move {
            let r = read_files(&input).await.and_then(|files| {
                let (name, text) = files.into_iter().next().ok_or("no file chosen")?;
                uploads::read_force_csv(&text).map_err(|e| format!("{name}: {}", e.reason)).map(|c| (name, c))
            });
            match r {
                Ok((name, csv)) => {
                    read.set(Some(Ok(format!("{name}: {}", csv.note()))));
                    state.commit(|s| s.imported_force = Some(csv.history));
                }
                Err(e) => read.set(Some(Err(format!("The force history could not be read: {e}")))),
            }
            input.set_value("");
        });
    };
    let stats = move || state.scenario.with(|s| s.imported_force.as_ref().and_then(uploads::force_stats));
    let findings = Memo::new(move |_| state.scenario.with(|s| s.imported_force.as_ref().map(|h| uploads::check_force(h, s)).unwrap_or_default()));
    view! {
        <div class="upload">
            <p class="hint">"A vertical contact force on the crossing rail from another simulation (e.g. SIMPACK, VI-Rail, GENSYS), as CSV rows "<code>"t [s], F [N]"</code>" (total force, including the static load; t = 0 where stage 1 would start its lead-in). It replaces stage 1; stages 2 and 3 use it. Commas, semicolons, tabs or spaces between the columns and a decimal comma are recognised."</p>
            <label class="file">"Upload force history (CSV) "
                <input type="file" accept=".csv,.txt,.dat" on:change=on_file data-testid="upload-force"/>
            </label>
            <ReadNote read=read what="force"/>
            {move || stats().map(|st| view! {
                <div class="note" data-testid="force-summary">
                    <p>{format!("Using an uploaded force history in place of stage 1: {} samples, t = {} … {} s.", st.samples, format_number(st.start_s), format_number(st.end_s))}</p>
                    <dl class="force-stats" data-testid="force-stats">
                        <div class="kv"><dt>"Peak"</dt><dd>{format!("{} kN", format_number((st.peak_n / 100.0).round() / 10.0))}</dd></div>
                        <div class="kv"><dt>"Mean (static)"</dt><dd>{format!("{} kN", format_number((st.mean_n / 100.0).round() / 10.0))}</dd></div>
                        <div class="kv"><dt>"Duration"</dt><dd>{format!("{} s", format_number(st.duration_s))}</dd></div>
                        <div class="kv"><dt>"Sampling"</dt><dd>{format!("{} Hz", format_number(st.sampling_hz.round()))}</dd></div>
                    </dl>
                    <button type="button" class="small" data-testid="force-remove" on:click=move |_| state.commit(|s| s.imported_force = None)>"Remove"</button>
                </div>
            })}
            <Show when=move || findings.with(|f| !f.is_empty())>
                <ul class="findings" role="alert">
                    <super::verdict_view::FindingItems findings=findings item_id="force-finding" fix_id="force-fix"/>
                </ul>
            </Show>
            <FieldErrors errors=Signal::derive(errors)/>
        </div>
    }
}

/// The soil as an editable table: one row per layer from the surface down; the last row is the
/// halfspace (or rests on rigid bedrock). Rows can be added, removed and moved.
#[component]
fn SoilTable() -> impl IntoView {
    let state = expect_context::<AppState>();
    let n = Memo::new(move |_| state.scenario.with(|s| s.soil.len()));
    let add = move |_| {
        state.commit(|s| {
            let above = s.soil.len().saturating_sub(1);
            let layer = s
                .soil
                .get(above.saturating_sub(1))
                .filter(|_| above > 0)
                .cloned()
                .map(|l| SoilLayer { thickness: Some(l.thickness.unwrap_or(1.0)), ..l })
                .unwrap_or(SoilLayer { thickness: Some(1.0), ..SoilLayer::seed_top_layer() });
            if s.soil_base == SoilBase::Halfspace && !s.soil.is_empty() {
                s.soil.insert(above, layer);
            } else {
                s.soil.push(layer);
            }
        })
    };
    view! {
        <div class="soil">
            <table class="soil-table" data-testid="soil-table">
                <caption class="sr-only">"Soil layers from the surface down"</caption>
                <thead><tr>
                    <th scope="col">"#"</th>
                    <th scope="col" title="Layer thickness">"h "<span class="unit">"[m]"</span></th>
                    <th scope="col" title="P-wave (dilatational) speed">"Cp "<span class="unit">"[m/s]"</span></th>
                    <th scope="col" title="S-wave (shear) speed">"Cs "<span class="unit">"[m/s]"</span></th>
                    <th scope="col" title="Density">"ρ "<span class="unit">"[kg/m³]"</span></th>
                    <th scope="col" title="Loss factor of both moduli">"η "<span class="unit">"[–]"</span></th>
                    <th scope="col"><span class="sr-only">"Actions"</span></th>
                </tr></thead>
                <tbody>
                    <For each=move || 0..n.get() key=|i| *i let:i>
                        <SoilRow i=i n=n/>
                    </For>
                </tbody>
            </table>
            <div class="row-actions">
                <button type="button" on:click=add data-testid="soil-add" disabled=move || { n.get() >= 20 }>"+ Add layer"</button>
            </div>
            <FieldErrors errors=Signal::derive(move || state.errors.with(|e| e.iter().filter(|e| e.path == "soil").map(|e| e.reason.clone()).collect()))/>
        </div>
    }
}

/// A soil column as the table heads it.
fn soil_column(name: &str) -> &'static str {
    match name {
        "thickness" => "h [m]",
        "dilatational_wave_speed" => "Cp [m/s]",
        "shear_wave_speed" => "Cs [m/s]",
        "density" => "ρ [kg/m³]",
        "loss_factor" => "η [–]",
        _ => "layer",
    }
}

/// Enforces the halfspace rule after a reorder: only the last layer has no thickness.
fn fix_thicknesses(s: &mut Scenario) {
    let n = s.soil.len();
    let halfspace = s.soil_base == SoilBase::Halfspace;
    for (i, l) in s.soil.iter_mut().enumerate() {
        if i + 1 == n && halfspace {
            l.thickness = None;
        } else if l.thickness.is_none() {
            l.thickness = Some(1.0);
        }
    }
}

#[component]
fn SoilRow(i: usize, n: Memo<usize>) -> impl IntoView {
    let state = expect_context::<AppState>();
    let is_half = move || i + 1 == n.get() && state.scenario.with(|s| s.soil_base == SoilBase::Halfspace);
    // Text typed into a cell that is not a number, per column: said instead of the older messages.
    let bad_cells = RwSignal::new(Vec::<(&'static str, String)>::new());
    let row_errors = move || {
        let bad = bad_cells.get();
        if !bad.is_empty() {
            return bad.iter().map(|(name, t)| not_a_number(&format!("Layer {}, {}", i + 1, soil_column(name)), t)).collect::<Vec<_>>();
        }
        state.errors.with(|e| {
            let p = format!("soil[{i}]");
            e.iter()
                .filter(|e| path_matches(&p, &e.path))
                .map(|e| {
                    let column = e.path.trim_start_matches(&p).trim_start_matches('.');
                    field_message(&format!("Layer {}, {}", i + 1, soil_column(column)), "", 1.0, &e.reason)
                })
                .collect::<Vec<_>>()
        })
    };
    let cell = move |name: &'static str, get: fn(&SoilLayer) -> Option<f64>, set: fn(&mut SoilLayer, f64)| {
        let bad = move || bad_cells.with(|b| b.iter().any(|(n, _)| *n == name));
        let invalid = move || {
            bad() || state.errors.with(|e| e.iter().any(|e| e.path == format!("soil[{i}].{name}")))
        };
        view! {
            <td>
                <input type="text" inputmode="decimal" class="num" class:bad=invalid
                    aria-label=format!("layer {} {}", i + 1, soil_column(name))
                    data-testid=format!("soil-{i}-{name}")
                    prop:value=move || state.scenario.with(|s| s.soil.get(i).and_then(get).map(format_number).unwrap_or_default())
                    on:change=move |ev| {
                        let text = event_target_value(&ev);
                        bad_cells.update(|b| b.retain(|(n, _)| *n != name));
                        match parse_number(&text) {
                            Some(v) if v.is_finite() => state.commit(|s| if let Some(l) = s.soil.get_mut(i) { set(l, v) }),
                            _ => bad_cells.update(|b| b.push((name, text))),
                        }
                    }/>
            </td>
        }
    };
    let mv = move |to: isize| {
        state.commit(|s| {
            let j = i as isize + to;
            if j >= 0 && (j as usize) < s.soil.len() {
                s.soil.swap(i, j as usize);
                fix_thicknesses(s);
            }
        })
    };
    view! {
        <tr data-testid=format!("soil-row-{i}") class:invalid=move || !row_errors().is_empty()>
            <th scope="row">{i + 1}</th>
            {move || if is_half() {
                view! { <td class="halfspace" data-testid=format!("soil-{i}-halfspace") title="The last layer reaches to infinite depth">"half\u{ad}space"</td> }.into_any()
            } else {
                cell("thickness", |l| l.thickness, |l, v| l.thickness = Some(v)).into_any()
            }}
            {cell("dilatational_wave_speed", |l| Some(l.dilatational_wave_speed), |l, v| l.dilatational_wave_speed = v)}
            {cell("shear_wave_speed", |l| Some(l.shear_wave_speed), |l, v| l.shear_wave_speed = v)}
            {cell("density", |l| Some(l.density), |l, v| l.density = v)}
            {cell("loss_factor", |l| Some(l.loss_factor), |l, v| l.loss_factor = v)}
            <td class="actions">
                <button type="button" class="icon" title="Move up" aria-label=format!("move layer {} up", i + 1) disabled={ i == 0 } on:click=move |_| mv(-1)>"↑"</button>
                <button type="button" class="icon" title="Move down" aria-label=format!("move layer {} down", i + 1) disabled=move || { i + 1 >= n.get() } on:click=move |_| mv(1)>"↓"</button>
                <button type="button" class="icon" title="Remove layer" aria-label=format!("remove layer {}", i + 1) data-testid=format!("soil-remove-{i}")
                    disabled=move || { n.get() <= 1 }
                    on:click=move |_| state.commit(|s| { if s.soil.len() > 1 { s.soil.remove(i); fix_thicknesses(s); } })>"✕"</button>
            </td>
        </tr>
        <Show when=move || !row_errors().is_empty()>
            <tr class="row-errors"><td colspan="7"><ul class="errors" role="alert">{move || row_errors().into_iter().map(|e| view! { <li>{e}</li> }).collect_view()}</ul></td></tr>
        </Show>
    }
}

/// A collapsible group of fields with its extra editors.
#[component]
fn FieldGroup(group: Group, #[prop(optional)] children: Option<Children>) -> impl IntoView {
    let state = expect_context::<AppState>();
    let paths = StoredValue::new(group.fields.iter().map(|f| f.path).collect::<Vec<&'static str>>());
    let prefix = match group.id {
        "track" => "track.vi_rail",
        "motiv" => "track.motiv",
        other => other,
    };
    let count = move || {
        state.errors.with(|e| {
            e.iter()
                .filter(|e| paths.with_value(|ps| ps.iter().any(|p| path_matches(p, &e.path))) || path_matches(prefix, &e.path))
                .count()
        })
    };
    view! {
        <details class="group" open=group.open data-testid=format!("group-{}", group.id)>
            <summary>
                <span>{group.title}</span>
                <Show when=move || { count() > 0 }>
                    <span class="badge bad">{move || format!("{} problem{}", count(), if count() == 1 { "" } else { "s" })}</span>
                </Show>
            </summary>
            <div class="group-body">
                {children.map(|c| c())}
                {group.fields.into_iter().map(|f| view! {
                    <Show when=move || state.scenario.with(|s| (f.visible)(s))>
                        <NumberField field=f/>
                    </Show>
                }).collect_view()}
            </div>
        </details>
    }
}

/// One-click comparisons from the seed: (label, presets to run; all but the last are pinned).
pub const COMPARISONS: [(&str, &str, &[&str]); 4] = [
    ("Speed", "80 vs 160 km/h (seed Fig. 4a–b)", &["reference", "speed-160"]),
    ("Wheel wear", "new vs hollow-worn wheel (Fig. 4c–d)", &["reference", "worn-wheel"]),
    ("Crossing type", "four crossing designs (Fig. 4e–f)", &["reference", "crossing-1-15", "crossing-steep", "crossing-short-ramp"]),
    ("Ballast stiffness", "×0.5, ×1, ×2 (Fig. 3)", &["ballast-half", "reference", "ballast-double"]),
];

/// Presets menu and the seed's comparisons.
#[component]
fn Presets() -> impl IntoView {
    let state = expect_context::<AppState>();
    let mut groups: Vec<(String, Vec<&'static presets::Preset>)> = vec![];
    for p in presets::all() {
        match groups.iter_mut().find(|g| g.0 == p.group) {
            Some(g) => g.1.push(p),
            None => groups.push((p.group.clone(), vec![p])),
        }
    }
    let matching = Memo::new(move |_| {
        state.scenario.with(|s| presets::matching(s).map(|p| p.id.clone()))
    });
    let preset_node = NodeRef::<leptos::html::Select>::new();
    sync_select(preset_node, move || matching.get().unwrap_or_default());
    let description = move || {
        matching.get().and_then(|id| presets::find(&id)).map(|p| p.description.clone()).unwrap_or_else(|| "Edited scenario (not a preset).".into())
    };
    view! {
        <section class="presets" aria-label="Presets">
            <div class="field choice">
                <label for="preset-select">"Preset"</label>
                <div class="inputs">
                    <select id="preset-select" data-testid="preset-select" node_ref=preset_node
                        on:change=move |ev| state.load_preset(&event_target_value(&ev))>
                        <option value="" selected=move || matching.get().is_none() disabled=true>"Modified (not a preset)"</option>
                        {groups.into_iter().map(|(g, ps)| view! {
                            <optgroup label=g>
                                {ps.into_iter().map(|p| {
                                    let id = p.id.clone();
                                    let id2 = p.id.clone();
                                    view! { <option value=id selected=move || matching.get().as_deref() == Some(id2.as_str())>{p.title.clone()}</option> }
                                }).collect_view()}
                            </optgroup>
                        }).collect_view()}
                    </select>
                </div>
            </div>
            <p class="hint" data-testid="preset-description">{description}</p>
            <div class="compare">
                <span class="compare-label">"Compare as in the seed:"</span>
                {COMPARISONS.iter().map(|(name, title, ids)| view! {
                    <button type="button" class="small" title=format!("{title}; replaces the pinned results")
                        data-testid=format!("compare-{}", name.to_lowercase().replace(' ', "-"))
                        on:click=move |_| state.compare(ids)>{*name}</button>
                }).collect_view()}
            </div>
        </section>
    }
}

/// Save and load the scenario as a JSON file (for uploads too big for a link), export results.
#[component]
fn Files() -> impl IntoView {
    let state = expect_context::<AppState>();
    let save = move |_| {
        let json = state.scenario.with_untracked(|s| s.to_json_pretty());
        if let Err(e) = dom::download_text("crossvib-scenario.json", "application/json", &json) {
            state.banner.set(Some(format!("Saving failed: {e}")));
        }
    };
    let export = move |_| {
        let Some(r) = state.results.get_untracked() else { return };
        match serde_json::to_string_pretty(r.as_ref()) {
            Ok(json) => {
                if let Err(e) = dom::download_text("crossvib-results.json", "application/json", &json) {
                    state.banner.set(Some(format!("Export failed: {e}")));
                }
            }
            Err(e) => state.banner.set(Some(format!("Export failed: {e}"))),
        }
    };
    let load = move |ev: leptos::ev::Event| {
        let Some(input) = input_of(&ev) else { return };
        leptos::task::spawn_local(async move {
            let r = read_files(&input).await.and_then(|files| {
                let (name, text) = files.into_iter().next().ok_or("no file chosen")?;
                scenario_from_file(&text).map_err(|e| format!("{name}: {e}"))
            });
            match r {
                Ok(s) => {
                    state.banner.set(None);
                    state.current_label.set(None);
                    state.load(s);
                }
                Err(e) => state.banner.set(Some(format!("The file could not be loaded: {e}. The current scenario is kept."))),
            }
            input.set_value("");
        });
    };
    let open_results = move |ev: leptos::ev::Event| {
        let Some(input) = input_of(&ev) else { return };
        leptos::task::spawn_local(async move {
            let r = read_files(&input).await.and_then(|files| {
                let (name, text) = files.into_iter().next().ok_or("no file chosen")?;
                let results: crate::results::Results =
                    serde_json::from_str(&text).map_err(|e| format!("{name} is not a crossvib results file ({e})"))?;
                if results.schema != crate::results::RESULTS_SCHEMA {
                    return Err(format!("{name} has schema \"{}\", not {}", results.schema, crate::results::RESULTS_SCHEMA));
                }
                Ok((name, results))
            });
            match r {
                Ok((name, results)) => {
                    state.banner.set(None);
                    state.pin_results(format!("file: {}", name.trim_end_matches(".json")), results);
                }
                Err(e) => state.banner.set(Some(format!("The results file could not be opened: {e}"))),
            }
            input.set_value("");
        });
    };
    view! {
        <section class="files" aria-label="Files">
            <button type="button" on:click=save data-testid="save-scenario">"Save scenario (JSON)"</button>
            <label class="file button">"Load scenario (JSON)"
                <input type="file" accept=".json,application/json" on:change=load data-testid="load-scenario"/>
            </label>
            <button type="button" on:click=export disabled=move || state.results.with(|r| r.is_none()) data-testid="export-results">"Export scenario + results (JSON)"</button>
            <label class="file button" title="Overlay results computed elsewhere (an exported results file, or the CLI's `crossvib run -o`) as a pinned scenario">"Pin a results file (JSON)"
                <input type="file" accept=".json,application/json" on:change=open_results data-testid="open-results"/>
            </label>
            <p class="hint">"Links hold the scenario, not uploaded data that is too large for a link: save the scenario as a file to share those."</p>
        </section>
    }
}

/// A scenario from a saved scenario file, or from an exported results file (its `scenario`).
pub fn scenario_from_file(text: &str) -> Result<Scenario, String> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| format!("not JSON ({e})"))?;
    let inner = if v.get("schema").and_then(|s| s.as_str()) == Some(crate::results::RESULTS_SCHEMA) {
        v.get("scenario").cloned().ok_or("a results file without its scenario")?
    } else {
        v
    };
    Scenario::from_json(&inner.to_string()).map_err(|e| e.to_string())
}

/// The whole input panel.
#[component]
pub fn Editors() -> impl IntoView {
    let state = expect_context::<AppState>();
    let mut groups = groups().into_iter();
    let mut take = |id: &str| {
        let g = groups.by_ref().find(|g| g.id == id);
        g
    };
    let wheel = take("wheel");
    let crossing = take("crossing");
    let track = take("track");
    let motiv = take("motiv");
    let vehicle = take("vehicle");
    let contact = take("contact");
    let receiver = take("receiver");
    let numerics = take("numerics");
    let assessment = take("assessment");
    let others = move || {
        state.errors.with(|e| {
            e.iter()
                .filter(|e| {
                    !["speed", "receiver", "wheel", "crossing", "track", "vehicle", "contact", "soil", "numerics", "imported_force", "assessment", "excitation"]
                        .iter()
                        .any(|p| path_matches(p, &e.path))
                })
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
        })
    };
    let is_design = move || state.scenario.with(|s| matches!(s.crossing.geometry, CrossingGeometry::Design(_)));
    let is_slices = move || !is_design();
    let is_measured = move || state.scenario.with(|s| matches!(s.wheel.profile, WheelProfile::Measured { .. }));
    view! {
        <div class="editors">
            <Presets/>
            <section class="main-fields" aria-label="Main parameters">
                {main_fields().into_iter().map(|f| view! { <NumberField field=f/> }).collect_view()}
            </section>
            <FieldErrors errors=Signal::derive(others)/>
            {wheel.map(|g| view! {
                <FieldGroup group=g>
                    <ChoiceField choice=WHEEL_PROFILE/>
                    <Chart kind=ChartKind::WheelProfile preview=true live=true aspect=0.5/>
                    <Show when=is_measured><WheelUpload/></Show>
                </FieldGroup>
            })}
            <super::source_view::SourcePanel/>
            {crossing.map(|g| view! {
                <FieldGroup group=g>
                    <ChoiceField choice=RUNNING_DIRECTION/>
                    <ChoiceField choice=CROSSING_KIND/>
                    <Chart kind=ChartKind::Crossing preview=true aspect=0.5/>
                    <Show when=is_slices><SlicesUpload/></Show>
                    <Show when=is_design><ChoiceField choice=RAMP_SHAPE/></Show>
                </FieldGroup>
            })}
            <details class="group" open=true data-testid="group-soil">
                <summary><span>"Soil layers (stage 3)"</span></summary>
                <div class="group-body">
                    <ChoiceField choice=SOIL_BASE/>
                    <SoilTable/>
                </div>
            </details>
            {receiver.map(|g| view! { <FieldGroup group=g><ChoiceField choice=RECEIVER_SIDE/><ChoiceField choice=VELOCITY_REFERENCE/></FieldGroup> })}
            {track.map(|g| view! { <FieldGroup group=g><ChoiceField choice=BALLAST_PLACEMENT/></FieldGroup> })}
            {motiv.map(|g| view! { <FieldGroup group=g><ChoiceField choice=GROUND_COUPLING/></FieldGroup> })}
            {vehicle.map(|g| view! { <FieldGroup group=g/> })}
            {contact.map(|g| view! { <FieldGroup group=g><ChoiceField choice=HERTZ_LAW/><ChoiceField choice=CONTACT_MODEL/></FieldGroup> })}
            <details class="group" data-testid="group-force">
                <summary><span>"Contact force from another simulation"</span></summary>
                <div class="group-body"><ForceUpload/></div>
            </details>
            {numerics.map(|g| view! { <FieldGroup group=g><ChoiceField choice=VEHICLE_DOFS/><ChoiceField choice=CAR_BODY/><ChoiceField choice=RAIL_RECEPTANCE/><ChoiceField choice=GROUND_VEHICLE/></FieldGroup> })}
            {assessment.map(|g| view! {
                <FieldGroup group=g>
                    <ChoiceField choice=FTA_CATEGORY/><ChoiceField choice=FTA_EVENTS/><ChoiceField choice=DIN_AREA/><ChoiceField choice=BS6472_PLACE/>
                    <ChoiceField choice=STD_FTA/><ChoiceField choice=STD_ISO/><ChoiceField choice=STD_BS/><ChoiceField choice=STD_DIN/><ChoiceField choice=STD_DAMAGE/>
                </FieldGroup>
            })}
            <Files/>
        </div>
    }
}
