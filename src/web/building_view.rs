//! The Building card (issue 22 item 4): no building (free field) or a preset, the building's
//! choices and numbers (in the scenario, so in the share link, validated like every field), the
//! path figure free field → foundation → floor, the room's sound, the floor's velocity history,
//! and a short text on why floors dominate and why the methods differ. Draws `Results.building`.

use super::building_fields::{building_fields, frequency_list_text, parse_frequency_list};
use super::chart::Chart;
use super::editors::{sync_select, Choice, ChoiceField, FieldErrors, NumberField};
use super::fields::{format_number, path_matches};
use super::state::AppState;
use crate::building::presets::BUILDING_PRESETS;
use crate::plots::ChartKind;
use crate::scenario::{BuildingMethod, DinRoute, FloorKind, Foundation, FtaAnalysis, FtaBuilding, Scenario};
use leptos::prelude::*;

/// A [`Choice`] of `s.receiver.building.<field>` (absent building: "").
macro_rules! building_choice {
    ($name:ident, $path:literal, $label:literal, $field:ident, $ty:ident { $($variant:ident => $value:literal, $text:literal),+ $(,)? }) => {
        const $name: Choice = Choice {
            path: concat!("receiver.building.", $path),
            label: $label,
            options: &[$(($value, $text)),+],
            get: |s| match s.receiver.building.as_ref().map(|b| b.$field) {
                $(Some($ty::$variant) => $value,)+
                None => "",
            },
            set: |s, v| {
                if let Some(b) = s.receiver.building.as_mut() {
                    $(if v == $value {
                        b.$field = $ty::$variant;
                    })+
                }
            },
        };
    };
}

building_choice!(METHOD, "method", "Transfer method", method, BuildingMethod {
    Din45672_3 => "din45672_3", "E DIN 45672-3:2023-02 tables",
    Fta => "fta", "FTA 2018 adjustments",
    Physical => "physical", "Physical (teaching model)",
});
building_choice!(FOUNDATION, "foundation", "Foundation", foundation, Foundation {
    Basement => "basement", "Basement",
    GroundFloor => "ground_floor", "Ground-floor slab or strip footing",
    Piles => "piles", "Piles (FTA and physical only)",
});
building_choice!(FLOOR, "floor", "Floor construction", floor, FloorKind {
    Concrete => "concrete", "Concrete",
    Timber => "timber", "Timber",
});
building_choice!(DIN_ROUTE, "din_route", "E DIN route", din_route, DinRoute {
    ViaFoundation => "via_foundation", "Ground → foundation → floor (Tables A.3–A.6)",
    Direct => "direct", "Ground → floor by f_e (Tables A.1/A.2)",
});
building_choice!(FTA_BUILDING, "fta_building", "FTA building type", fta_building, FtaBuilding {
    WoodFrame => "wood_frame", "Wood frame",
    Commercial1To2Storey => "commercial1_to2_storey", "1–2 storey commercial",
    Masonry2To4Storey => "masonry2_to4_storey", "2–4 storey masonry",
    LargeMasonryOnPiles => "large_masonry_on_piles", "Large masonry on piles",
    LargeMasonryOnSpreadFootings => "large_masonry_on_spread_footings", "Large masonry on spread footings",
    FoundationInRock => "foundation_in_rock", "Foundation in rock",
});
building_choice!(FTA_ANALYSIS, "fta_analysis", "FTA analysis", fta_analysis, FtaAnalysis {
    General => "general", "General (one coupling loss)",
    Detailed => "detailed", "Detailed (coupling loss per band, Nelson 1987)",
});

/// The building's transfer method in the words of its choice (`None` without a building).
pub(super) fn method_label(s: &Scenario) -> Option<&'static str> {
    let key = (METHOD.get)(s);
    METHOD.options.iter().find(|(k, _)| *k == key).map(|(_, text)| *text)
}

fn method_is(s: &Scenario, m: BuildingMethod) -> bool {
    s.receiver.building.as_ref().is_some_and(|b| b.method == m)
}

/// The picker's value: `none`, a preset's key when the building is that preset, else `custom`.
fn picked(s: &Scenario) -> String {
    match &s.receiver.building {
        None => "none".into(),
        Some(b) => BUILDING_PRESETS.iter().find(|p| (p.building)() == *b).map_or("custom".into(), |p| p.key.into()),
    }
}

const TEACHING: &[(&str, &str)] = &[
    ("Why a floor resonance can dominate", "A floor is a plate on its supports with a natural frequency f_e (timber 10–20 Hz, concrete 20–40 Hz). Driven at its base near f_e it moves about 1/(2ζ) times as much as the base (ζ = 0.05: ×10, +20 dB); far below it follows the foundation, far above it moves less, as (f_e/f)². So the band at f_e can rise above every other band on the floor even where the ground had little there, and the verdict follows that one band."),
    ("Why the three methods differ", "E DIN 45672-3's tables are averages of measured transfers in German buildings (ground → foundation by foundation type, foundation → floor against f/f_e), so they include what a building typically does without modelling it. FTA 2018's general assessment uses a few general adjustments: one coupling loss per building type, 2 dB per floor, +6 dB of floor amplification; its detailed analysis takes the coupling loss per band (Nelson 1987). The physical model averages the free-field wave over the footprint, sets the building's mass on the soil's dynamic stiffness under the footprint, and puts a damped oscillator on top: a teaching model with a rigid foundation hit by one plane wave (see its limits in the model document), so it shows the mechanisms, not a prediction to sign."),
    ("From the floor to the room", "The vibrating floor radiates sound W = ρc S σ ⟨v²⟩; the room's absorption A sets the reverberant level, L_p ≈ L_W + 6 − 10 log A. For a typical room this is close to Kurzweil's rule that L_p [dB re 20 µPa] ≈ L_v [VdB re 1 µin/s] of the floor."),
];

/// The room's ground-borne noise in words.
fn noise_line(n: &crate::building::GroundBorneNoise) -> String {
    let mut parts = vec![format!("L_Aeq {} dB(A)", format_number((n.la_eq_db * 10.0).round() / 10.0))];
    for (name, v) in [("L_AS,max", n.la_max_slow_db), ("L_AF,max", n.la_max_fast_db), ("FTA ground-borne noise", n.fta_dba)] {
        if let Some(v) = v {
            parts.push(format!("{name} {} dB(A)", format_number((v * 10.0).round() / 10.0)));
        }
    }
    format!("Sound in the room: {}.", parts.join(", "))
}

/// The card.
#[component]
pub fn BuildingCard() -> impl IntoView {
    let state = expect_context::<AppState>();
    let has_building = move || state.scenario.with(|s| s.receiver.building.is_some());
    let node = NodeRef::<leptos::html::Select>::new();
    sync_select(node, move || state.scenario.with(picked));
    let on_pick = move |ev: leptos::ev::Event| {
        let v = event_target_value(&ev);
        if v == "custom" {
            return;
        }
        state.commit(|s| s.receiver.building = BUILDING_PRESETS.iter().find(|p| p.key == v).map(|p| (p.building)()));
    };
    let errors = move || {
        state.errors.with(|e| {
            e.iter()
                .filter(|e| path_matches("receiver.building", &e.path) && !building_fields().iter().any(|f| path_matches(f.path, &e.path)))
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
        })
    };
    let result = move || state.display.with(|r| r.as_ref().and_then(|r| r.building.as_ref().map(|b| (b.clone(), noise_line(&b.ground_borne_noise)))));
    let indoor_kb_fmax = move || state.display.with(|r| r.as_ref().filter(|r| r.building.is_some()).and_then(|r| r.assessment.as_ref()?.value("din4150_kb_fmax")));
    view! {
        <section class="stage-card" data-testid="card-building" aria-label="Inside the building">
            <header><h2>"Inside the building"</h2></header>
            <p class="explain">"Every criterion is written for people indoors. Put a building at the receiver to carry the free-field ground vibration to a floor and its room; the assessment then uses the floor's values, with the free field's beside them."</p>
            <div class="field choice">
                <label for="building-preset">"Building at the receiver"</label>
                <div class="inputs">
                    <select id="building-preset" data-testid="building-preset" node_ref=node on:change=on_pick>
                        <option value="none">"No building (free field)"</option>
                        {BUILDING_PRESETS.iter().map(|p| view! { <option value=p.key>{p.description}</option> }).collect_view()}
                        <option value="custom" disabled=true>"Edited (no preset)"</option>
                    </select>
                </div>
            </div>
            <Show when=has_building>
                <div class="building-editors" data-testid="building-editors">
                    <ChoiceField choice=METHOD/>
                    <ChoiceField choice=FOUNDATION/>
                    <ChoiceField choice=FLOOR/>
                    <Show when=move || state.scenario.with(|s| method_is(s, BuildingMethod::Din45672_3))><ChoiceField choice=DIN_ROUTE/></Show>
                    <Show when=move || state.scenario.with(|s| method_is(s, BuildingMethod::Fta))>
                        <ChoiceField choice=FTA_BUILDING/><ChoiceField choice=FTA_ANALYSIS/>
                    </Show>
                    {building_fields().into_iter().map(|f| view! {
                        <Show when=move || state.scenario.with(|s| (f.visible)(s))><NumberField field=f/></Show>
                    }).collect_view()}
                    <div class="field">
                        <label for="building-further-fe">"Further floor natural frequencies f_e [Hz]"</label>
                        <div class="inputs">
                            <input type="text" id="building-further-fe" data-testid="building-further-fe" inputmode="decimal"
                                prop:value=move || state.scenario.with(|s| s.receiver.building.as_ref().map(|b| frequency_list_text(&b.floor_natural_frequencies_hz)).unwrap_or_default())
                                on:change=move |ev| {
                                    let list = parse_frequency_list(&event_target_value(&ev));
                                    state.commit(|s| if let Some(b) = s.receiver.building.as_mut() { b.floor_natural_frequencies_hz = list });
                                }/>
                        </div>
                    </div>
                    <p class="hint">{move || state.scenario.with(|s| s.receiver.building.as_ref().map(|b| {
                        if b.floor_natural_frequencies_hz.is_empty() {
                            "One floor natural frequency is predicted; list further possible ones (comma-separated, at most 12) to predict each on its own.".to_string()
                        } else {
                            "Each f_e is predicted on its own (E DIN 45672-3 §5.4.4), never their envelope; the verdicts use the worst case.".to_string()
                        }
                    }).unwrap_or_default())}</p>
                    <FieldErrors errors=Signal::derive(errors)/>
                </div>
            </Show>
            {move || result().map(|(b, noise)| view! {
                <p class="explain" data-testid="building-summary">{format!("{}. Worst case: f_e = {} Hz. {}", b.method_source, b.worst().map_or(String::new(), |c| format_number(c.floor_natural_frequency_hz)), noise)}</p>
                {(b.cases.len() > 1).then(|| view! {
                    <p class="explain" data-testid="building-cases">{format!("KB_Fmax by f_e (E DIN 45672-3 Clause 7, from the floor's bands): {}.",
                        b.cases.iter().enumerate().map(|(i, c)| format!("{} Hz {}{}", format_number(c.floor_natural_frequency_hz), crate::format::sig(c.din_clause_7.kb_fmax, 3), if i == b.worst_case { " (worst: the verdicts use it)" } else { "" })).collect::<Vec<_>>().join("; "))}</p>
                })}
                {kb_fmax_words(&b, indoor_kb_fmax()).map(|w| view! { <p class="explain" data-testid="building-kb-words">{w}</p> })}
                <ul class="notes">{b.notes.iter().map(|n| view! { <li>{n.clone()}</li> }).collect_view()}</ul>
            })}
            <Show when=has_building>
                <div class="charts wide">
                    <Chart kind=ChartKind::BuildingPath aspect=0.45/>
                    <Chart kind=ChartKind::BuildingRoom aspect=0.4/>
                    <Chart kind=ChartKind::BuildingHistory aspect=0.4/>
                </div>
            </Show>
            <details class="explain">
                <summary>"Floors, methods and rooms, for students"</summary>
                <dl>{TEACHING.iter().map(|(k, v)| view! { <dt>{*k}</dt><dd>{*v}</dd> }).collect_view()}</dl>
            </details>
        </section>
    }
}

/// Why the card's KB_Fmax (E DIN 45672-3 Clause 7, from the bands) and the Assessment card's (DIN
/// 4150-2, from the floor's time history) differ, in words with both numbers.
fn kb_fmax_words(b: &crate::building::BuildingOutput, measured: Option<f64>) -> Option<String> {
    let c = b.worst()?.din_clause_7;
    let m = measured.filter(|m| m.is_finite() && *m > 0.0 && c.kb_ftm > 0.0)?;
    Some(format!(
        "KB_Fmax {} here is E DIN 45672-3's prediction from the floor's band levels: the mean KB value over the passage (its energy over the averaging time, KB_FTm {}) times 1.5 (Formula (10)). The Assessment card's KB_Fmax {} is DIN 4150-2's reading of the floor's time history: the highest value of a 0.125 s running average. A crossing's impacts are short, so that highest value is {} times the passage's mean, not 1.5; neither number is wrong, they answer different questions (the draft's rule of thumb for a steady passage, the measurement's peak).",
        crate::format::sig(c.kb_fmax, 3),
        crate::format::sig(c.kb_ftm, 3),
        crate::format::sig(m, 3),
        crate::format::sig(m / c.kb_ftm, 2)
    ))
}
