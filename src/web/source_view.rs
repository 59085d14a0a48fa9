//! The Source panel (issue 25 item 4): the discrete source (crossing, wheel flat, rail joint) and
//! the plain-line roughness that combines with any of them, its spectrum and numbers
//! (`source_fields`), and the upload of a measured spectrum (CSV, EN 15610 style) with its
//! findings. The source in words heads the panel, as it heads every chart.

use super::editors::{Choice, ChoiceField, FieldErrors, NumberField, ReadNote, FLAT_SHAPE, SOURCE};
use super::fields::path_matches;
use super::source_fields::{roughness_fields, set_plain_line, set_spectrum, source_fields, spectrum};
use super::state::AppState;
use crate::scenario::{uploads, DiscreteSource, Roughness};
use leptos::prelude::*;

const SPECTRUM: Choice = Choice {
    path: "excitation.roughness.spectrum",
    label: "Roughness spectrum",
    options: &[
        ("iso3095_limit", "ISO 3095:2013 limit + track irregularity"),
        ("measured", "Measured spectrum (upload CSV)"),
        ("tone", "A single tone (for checks)"),
    ],
    get: |s| spectrum(s).unwrap_or("iso3095_limit"),
    set: set_spectrum,
};

/// Upload of a measured roughness: CSV rows `wavelength [m], level [dB re 1 µm]`, read with the
/// library's reader; in use at once (the scenario's long-wavelength part kept), with findings.
#[component]
fn RoughnessUpload() -> impl IntoView {
    let state = expect_context::<AppState>();
    let read = RwSignal::new(None::<Result<String, String>>);
    let on_file = move |ev: leptos::ev::Event| {
        let Some(input) = super::editors::input_of(&ev) else { return };
        leptos::task::spawn_local(async move {
            let r = super::editors::read_files(&input).await.and_then(|files| {
                let (name, text) = files.into_iter().next().ok_or("no file chosen")?;
                uploads::read_roughness_csv(&text).map_err(|e| format!("{name}: {e}")).map(|r| (name, r))
            });
            match r {
                Ok((name, mut r)) => {
                    read.set(Some(Ok(format!("{name}: {}", uploads::describe_roughness(&r).unwrap_or_default()))));
                    state.commit(|s| {
                        if let (Roughness::Measured { long_wavelength, .. }, Some(Roughness::Measured { long_wavelength: own, .. })) = (&mut r, &s.excitation.roughness) {
                            *long_wavelength = *own;
                        }
                        s.excitation.roughness = Some(r)
                    });
                }
                Err(e) => read.set(Some(Err(format!("The roughness could not be read: {e}")))),
            }
            input.set_value("");
        });
    };
    let in_use = move || state.scenario.with(|s| s.excitation.roughness.as_ref().and_then(uploads::describe_roughness).filter(|_| spectrum(s) == Some("measured")));
    let findings = Memo::new(move |_| state.scenario.with(|s| s.excitation.roughness.as_ref().map(uploads::check_roughness).unwrap_or_default()));
    view! {
        <div class="upload">
            <p class="hint">"A measured combined (wheel + rail) roughness, as CSV rows "<code>"wavelength [m], level [dB re 1 µm]"</code>" in one-third-octave bands (EN 15610 style), in either order; beyond the longest wavelength the track-irregularity PSD below is added. Commas, semicolons, tabs or spaces and a decimal comma are recognised."</p>
            <label class="file">"Upload roughness spectrum (CSV) "
                <input type="file" accept=".csv,.txt,.dat" on:change=on_file data-testid="upload-roughness"/>
            </label>
            <ReadNote read=read what="roughness"/>
            {move || in_use().map(|t| view! { <p class="note" data-testid="roughness-in-use">"In use: "{t}</p> })}
            <Show when=move || findings.with(|f| !f.is_empty())>
                <ul class="findings" role="alert">
                    <super::verdict_view::FindingItems findings=findings item_id="roughness-finding" fix_id="roughness-fix"/>
                </ul>
            </Show>
        </div>
    }
}

/// The source group of the input panel.
#[component]
pub fn SourcePanel() -> impl IntoView {
    let state = expect_context::<AppState>();
    let plain = move || state.scenario.with(|s| s.excitation.roughness.is_some());
    let words = move || state.scenario.with(crate::plots::source_words);
    let count = move || state.errors.with(|e| e.iter().filter(|e| path_matches("excitation", &e.path)).count());
    let errors = move || {
        state.errors.with(|e| {
            // The measured spectrum's own (its numbers have no box of their own).
            e.iter()
                .filter(|e| e.path == "excitation.roughness" || ["excitation.roughness.wavelengths_m", "excitation.roughness.levels_db"].iter().any(|p| path_matches(p, &e.path)))
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
        })
    };
    view! {
        <details class="group" open=true data-testid="group-source">
            <summary>
                <span>"Source"</span>
                <Show when=move || { count() > 0 }>
                    <span class="badge bad">{move || format!("{} problem{}", count(), if count() == 1 { "" } else { "s" })}</span>
                </Show>
            </summary>
            <div class="group-body">
                <p class="note source-words" data-testid="source-words">{words}</p>
                <ChoiceField choice=SOURCE/>
                <Show when=move || state.scenario.with(|s| s.excitation.discrete == DiscreteSource::WheelFlat)><ChoiceField choice=FLAT_SHAPE/></Show>
                {source_fields().into_iter().map(|f| view! {
                    <Show when=move || state.scenario.with(|s| (f.visible)(s))><NumberField field=f/></Show>
                }).collect_view()}
                <div class="field choice">
                    <label class="toggle" title="Random roughness along the whole track (combined wheel + rail) through stage 3's linear model: the results show the plain line, the source alone, both, and the excess over plain line">
                        <input type="checkbox" data-testid="plain-line-toggle" prop:checked=plain
                            on:change=move |ev| {
                                let on = event_target_checked(&ev);
                                state.commit(|s| set_plain_line(s, on));
                            }/>
                        " + plain-line roughness (the excess over plain line)"
                    </label>
                </div>
                <Show when=plain>
                    <ChoiceField choice=SPECTRUM/>
                    {roughness_fields().into_iter().map(|f| view! {
                        <Show when=move || state.scenario.with(|s| (f.visible)(s))><NumberField field=f/></Show>
                    }).collect_view()}
                    <Show when=move || state.scenario.with(|s| spectrum(s) == Some("measured"))><RoughnessUpload/></Show>
                    <FieldErrors errors=Signal::derive(errors)/>
                </Show>
            </div>
        </details>
    }
}
