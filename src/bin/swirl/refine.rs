//! `swirl sweep FILE --refine`: the coarse grid, then round after round the points the
//! refinement adds along the contour (`swirl::study::refine`), until it converges.

use super::{effective_config, SweepArgs};
use std::fs;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Mutex;
use swirl::config::Config;
use swirl::io::atomic::write_atomic;
use swirl::protocol::run::RunSummary;
use swirl::study::point::{estimated_core_hours, finished, remaining_share};
use swirl::study::refine::{self, Lattice, RefineSpec, Rounds, Sample, Standing};
use swirl::study::{self, folder, Plan, ResultRow};

pub fn sweep_refined(args: &SweepArgs) -> Result<(), String> {
    let path = args
        .file
        .as_ref()
        .expect("clap: --refine requires a sweep file");
    let origin = path.display().to_string();
    let text = fs::read_to_string(path).map_err(|e| format!("{origin}: {e}"))?;
    let mut file = study::SweepFile::parse(&text, &origin)?;
    if !args.seeds.is_empty() {
        file.seeds = args.seeds.clone();
        file.quick.seeds = None;
    }
    let spec = file.refine.clone().ok_or_else(|| {
        format!(
            "{origin}: --refine needs a [refine] section (quantity, level, resolution, error), \
             e.g.\n[refine]\nquantity = \"f_ordered\"\nlevel = 0.25\nresolution = {{ A = 1, P = 10 }}\n\
             error = {{ A = 0.5, P = 5 }}"
        )
    })?;
    let lattice = file.lattice(&origin)?;
    let fidelity = args.fidelity.unwrap_or(study::Fidelity::Paper);
    let mut plan = file.coarse_plan(fidelity);
    if let Some(c) = args.cycles {
        plan.insert_common(&[format!("protocol.cycles={c}")]);
    }
    study::sweep::refuse_varied_sets(&plan, &args.config.set)?;
    let seeds: Vec<u64> = file.seeds_at(fidelity);
    let mut rounds = Rounds {
        starts: vec![0],
        why: vec!["coarse grid".into(); plan.points.len()],
    };
    let mut configs = point_configs(args, &plan, 0)?;
    let context = Context {
        args,
        title: &file.title,
        spec: &spec,
        lattice: &lattice,
        seeds: &seeds,
    };

    if !args.estimate {
        fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
        folder::claim_refined_folder(&args.out, &plan)?;
        write_atomic(&args.out.join("sweep.toml"), text.as_bytes())
            .map_err(|e| format!("{}: {e}", args.out.display()))?;
    }
    if let Some(tasks) = args.slurm {
        return super::study::write_slurm_script(args, tasks);
    }
    let stop = super::study::stop_on_signals()?;
    let jobs = super::study::jobs_of(args);
    let point_dir = |plan: &Plan, i: usize| args.out.join("points").join(&plan.points[i].name);
    let in_shard = |position: usize| {
        args.shard
            .is_none_or(|s| position % s.count == s.number - 1)
    };
    let mut summaries: Vec<Option<RunSummary>> = Vec::new();
    let converged = loop {
        let round = rounds.starts.len() - 1;
        let start = rounds.starts[round];
        let members: Vec<usize> = (start..plan.points.len()).collect();
        let done: Vec<Option<RunSummary>> = members
            .iter()
            .map(|&i| finished(&configs[i], &point_dir(&plan, i)))
            .collect();
        if done.iter().any(Option::is_none) {
            let chosen: Vec<usize> = members
                .iter()
                .filter(|&&i| in_shard(i - start))
                .copied()
                .collect();
            let left: f64 = chosen
                .iter()
                .map(|&i| {
                    estimated_core_hours(&[&configs[i]])
                        * remaining_share(&configs[i], &point_dir(&plan, i))
                })
                .sum();
            let line = format!(
                "{}: refinement round {round}, {} of its {} points{} at {} fidelity, about {left:.2} \
                 core-hours still to run; later rounds follow from its results",
                plan.title,
                chosen.len(),
                members.len(),
                args.shard
                    .map_or(String::new(), |s| format!(" (shard {}/{})", s.number, s.count)),
                plan.fidelity.name()
            );
            if args.estimate {
                println!("{line}");
                return Ok(());
            }
            eprintln!("{line}");
            let results = run_round(args, &plan, &configs, &chosen, jobs, &stop)?;
            let failed: Vec<String> = results.iter().filter_map(|r| r.clone().err()).collect();
            if !failed.is_empty() || args.shard.is_some() {
                summaries.truncate(start);
                let finished_now: Vec<Option<RunSummary>> = members
                    .iter()
                    .map(|&i| finished(&configs[i], &point_dir(&plan, i)))
                    .collect();
                summaries.extend(finished_now);
                write_outputs(&context, &plan, &rounds, &configs, &summaries, false)?;
                if !failed.is_empty() {
                    return Err(format!(
                        "{} point(s) did not finish:\n  {}",
                        failed.len(),
                        failed.join("\n  ")
                    ));
                }
                let all = rounds.last_round_finished(&summaries, plan.points.len());
                println!(
                    "refinement round {round}: this shard's {} points are finished; {}",
                    chosen.len(),
                    if all {
                        "the round is complete: run the same command again to plan the next"
                    } else {
                        "when every shard has finished, run the same command again for the next round"
                    }
                );
                return Ok(());
            }
            summaries.truncate(start);
            summaries.extend(
                members
                    .iter()
                    .map(|&i| finished(&configs[i], &point_dir(&plan, i))),
            );
        } else {
            summaries.truncate(start);
            summaries.extend(done);
        }
        let samples = samples_of(&plan, &lattice, &spec, &summaries);
        let additions = refine::next_round(&spec, &lattice, &seeds, &samples);
        if additions.is_empty() {
            break true;
        }
        let first = plan.points.len();
        refine::extend_plan(&mut plan, &lattice, &additions);
        rounds.starts.push(first);
        rounds.why.extend(additions.iter().map(|a| a.why.clone()));
        configs.extend(point_configs(args, &plan, first)?);
        if !args.estimate {
            folder::claim_refined_folder(&args.out, &plan)?;
            write_outputs(&context, &plan, &rounds, &configs, &summaries, false)?;
        }
        eprintln!(
            "refinement round {}: {} points added (why: {})",
            rounds.starts.len() - 1,
            additions.len(),
            args.out.join("refinement.md").display()
        );
    };
    if args.estimate {
        println!(
            "{}: the refinement has converged in {}: {} points, nothing left to run",
            plan.title,
            args.out.display(),
            plan.points.len()
        );
        return Ok(());
    }
    write_outputs(&context, &plan, &rounds, &configs, &summaries, converged)?;
    println!(
        "the refinement converged after {}: {} points; results in {}, why each point \
         was added in {}",
        swirl::study::refine::count_of_rounds(rounds.starts.len()),
        plan.points.len(),
        args.out.join("results.csv").display(),
        args.out.join("refinement.md").display()
    );
    Ok(())
}

/// The configurations of the plan's points from `first` on.
fn point_configs(args: &SweepArgs, plan: &Plan, first: usize) -> Result<Vec<Config>, String> {
    plan.points[first..]
        .iter()
        .map(|p| {
            effective_config(&args.config, &p.sets).map_err(|e| format!("point {}: {e}", p.name))
        })
        .collect()
}

/// Run the points `chosen`, `jobs` at a time, each locked (several processes may share the
/// folder), with a line per point as it ends.
fn run_round(
    args: &SweepArgs,
    plan: &Plan,
    configs: &[Config],
    chosen: &[usize],
    jobs: usize,
    stop: &AtomicBool,
) -> Result<Vec<Result<RunSummary, String>>, String> {
    let log = Mutex::new(());
    let holder = crate::command_line();
    let options = study::sweep::RunOptions {
        jobs,
        checkpoint_every: args.checkpoint_every,
        stop,
        resume_hint: "run the same swirl sweep --refine command again (finished points are kept)",
        holder: &holder,
        waiting: &|point, holder| {
            let _guard = log.lock();
            eprintln!("waiting for {}: it is running in {holder}", point.name);
        },
    };
    study::sweep::run_points(
        plan,
        configs,
        chosen,
        &args.out,
        &options,
        &|point, outcome, s| {
            let _guard = log.lock();
            eprintln!("{}", super::study::point_line(point, outcome, s));
        },
    )
}

/// The finished runs as the refinement reads them.
fn samples_of(
    plan: &Plan,
    lattice: &Lattice,
    spec: &RefineSpec,
    summaries: &[Option<RunSummary>],
) -> Vec<Sample> {
    plan.points
        .iter()
        .zip(summaries)
        .filter_map(|(p, s)| {
            let s = s.as_ref()?;
            let (coords, seed) = refine::place_of(p, lattice)?;
            Some(Sample {
                coords,
                seed,
                value: spec.value_of(s.f_hex.mean, s.f_sq.mean),
            })
        })
        .collect()
}

/// What every round of one refinement shares.
struct Context<'a> {
    args: &'a SweepArgs,
    title: &'a str,
    spec: &'a RefineSpec,
    lattice: &'a Lattice,
    /// The sweep's own seeds, those of every new place.
    seeds: &'a [u64],
}

/// The results file (results.csv, or the shard's file with its points of every round),
/// refinement.md and refinement-contour.csv.
fn write_outputs(
    context: &Context,
    plan: &Plan,
    rounds: &Rounds,
    configs: &[Config],
    summaries: &[Option<RunSummary>],
    converged: bool,
) -> Result<(), String> {
    let Context {
        args,
        title,
        spec,
        lattice,
        seeds,
    } = *context;
    let out: &Path = &args.out;
    let io_err = |e: std::io::Error| format!("{}: {e}", out.display());
    let mut rows: Vec<ResultRow> = Vec::new();
    for (i, s) in summaries.iter().enumerate() {
        let (_, position) = rounds.round_of(i);
        let mine = args
            .shard
            .is_none_or(|sh| position % sh.count == sh.number - 1);
        if let (true, Some(s)) = (mine, s) {
            rows.push(ResultRow::new(&plan.points[i], plan.fidelity, s));
        }
    }
    let file_name = args
        .shard
        .map_or_else(|| "results.csv".to_owned(), |s| s.file_name());
    write_atomic(&out.join(&file_name), study::results_csv(&rows).as_bytes()).map_err(io_err)?;
    let samples = samples_of(plan, lattice, spec, summaries);
    let crossings = refine::crossings(spec, lattice, &samples);
    let full = refine::full_grid_places(spec, lattice);
    // The full grid's cost: each place once per seed, priced like a point of this plan there.
    let template = &plan.points[0];
    let mut full_hours = 0.0;
    for place in &full {
        let mut own: Vec<String> = lattice
            .keys
            .iter()
            .zip(place)
            .map(|(k, v)| format!("{k}={}", refine::number_text(*v)))
            .collect();
        own.push(format!("seed={}", seeds[0]));
        let p = study::Point::new(0, template.common_sets(), own);
        let c = effective_config(&args.config, &p.sets)
            .map_err(|e| format!("point {}: {e}", p.name))?;
        full_hours += estimated_core_hours(&[&c]) * seeds.len() as f64;
    }
    let places = refine::sites(
        &plan
            .points
            .iter()
            .filter_map(|p| refine::place_of(p, lattice))
            .map(|(coords, seed)| Sample {
                coords,
                seed,
                value: 0.0,
            })
            .collect::<Vec<_>>(),
    )
    .len();
    let config_refs: Vec<&Config> = configs.iter().collect();
    let measured: f64 = summaries
        .iter()
        .flatten()
        .map(|s| s.wall_time_seconds / 3600.0)
        .sum();
    let standing = Standing {
        converged,
        round_finished: rounds.last_round_finished(summaries, plan.points.len()),
        crossings: &crossings,
        places,
        runs: plan.points.len(),
        full_places: full.len(),
        full_runs: full.len() * seeds.len(),
        plan_core_hours: estimated_core_hours(&config_refs),
        full_core_hours: full_hours,
        measured_core_hours: measured,
    };
    let md = refine::refinement_md(title, spec, lattice, plan, rounds, &standing);
    write_atomic(&out.join("refinement.md"), md.as_bytes()).map_err(io_err)?;
    let csv = refine::contour_csv(spec, lattice, &crossings);
    write_atomic(&out.join("refinement-contour.csv"), csv.as_bytes()).map_err(io_err)?;
    Ok(())
}
