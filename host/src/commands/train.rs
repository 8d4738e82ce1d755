//! `bot-host train`: a learner against a bridge bot (or a host agent), with a progress bar,
//! checkpoints, metrics and Ctrl-C that saves before it exits.

use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, bail};
use bot_host_learners::{Progress, TrainConfig, TrainHooks, Versus, names, train_with_expert};
use bot_host_nn::NnError;
use bot_host_nn::checkpoint::Checkpoint;
use bot_host_policy::{Agent, Delegate, PoolEnv, VecEnv};
use indicatif::{ProgressBar, ProgressStyle};

use crate::cli::TrainArgs;
use crate::learned::{algorithms, load_checkpoint_agent};
use crate::lineup::{SlotAgent, make_host_agent, player_count, resolve};
use crate::plugin::{Pool, SearchPath};
use crate::scenario::ScenarioPool;

/// The device named by `--device`.
pub fn device(name: &str) -> anyhow::Result<tch::Device> {
    let backend = bot_host_nn::Backend::probe();
    match name {
        "auto" => Ok(backend.default_device()),
        "cpu" => Ok(tch::Device::Cpu),
        "cuda" | "cuda:0" if backend.cuda_devices > 0 => Ok(tch::Device::Cuda(0)),
        "cuda" | "cuda:0" => bail!(
            "--device {name}: no CUDA device is visible (libtorch {}, CUDA linked: {})",
            backend.libtorch,
            backend.cuda_linked
        ),
        other => bail!("--device {other}: expected cpu, cuda or auto"),
    }
}

/// The expert of scheme 2 (of an algorithm that learns from one first): a host agent, a
/// checkpoint, or a bot of the bridge. A bridge bot stands in for the learner's slot during
/// the expert phase ([`Delegate`]): the bridge reports what it played (ABI 2 `taken`), and
/// those are the actions the world model learns from.
fn expert_agent(
    expert: &SlotAgent,
    spec: &bot_host_sdk::EnvSpec,
    device: tch::Device,
) -> anyhow::Result<Box<dyn Agent + Send>> {
    match expert {
        SlotAgent::Host(n) => Ok(make_host_agent(n)),
        SlotAgent::Checkpoint(p) => {
            load_checkpoint_agent(std::path::Path::new(p), spec, device, false)
        }
        SlotAgent::Bridge(b) => Ok(Box::new(Delegate::new(b.clone()))),
        SlotAgent::External => bail!("--expert external: not an agent the host can run"),
    }
}

struct BarHooks {
    bar: ProgressBar,
    stop: Arc<AtomicBool>,
}

impl TrainHooks for BarHooks {
    fn on_progress(&mut self, p: &Progress) {
        self.bar.set_position(p.env_steps);
        self.bar.set_message(format!(
            "{:.0} steps/s · return {:.3} · win {:.1}% · cost {:.3}",
            p.steps_per_s,
            p.mean_return,
            100.0 * p.win_rate,
            p.mean_cost
        ));
    }

    fn should_stop(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }

    fn on_resume(&mut self, from: Option<&Checkpoint>, damaged: &[NnError]) {
        // On stderr whether or not the bar is drawn (it is hidden when stderr is no terminal).
        self.bar.suspend(|| {
            for e in damaged {
                eprintln!("skipping a damaged checkpoint: {e}");
            }
            match from {
                Some(c) => eprintln!(
                    "resuming from {} ({} env steps)",
                    c.path.display(),
                    c.meta.env_steps
                ),
                None => eprintln!("nothing to resume: training from the start"),
            }
        });
    }
}

pub fn run(search: &SearchPath, args: &TrainArgs) -> anyhow::Result<ExitCode> {
    let registry = algorithms();
    let algo = bot_host_learners::find(&registry, &args.agent).map_err(|_| {
        anyhow::anyhow!(
            "--agent {}: unknown algorithm (valid: {})",
            args.agent,
            names(&registry)
        )
    })?;
    match (algo.learns_from_expert(), args.scheme, &args.expert) {
        (false, 2, _) | (false, _, Some(_)) => {
            let (titles, names): (Vec<&str>, Vec<&str>) = registry
                .iter()
                .filter(|a| a.learns_from_expert())
                .map(|a| (a.title(), a.name()))
                .unzip();
            bail!(
                "--scheme and --expert are {}'s (--agent {})",
                titles.join("'s or "),
                names.join(" or --agent ")
            )
        }
        (true, 2, None) => {
            bail!("--scheme 2 needs --expert A: the agent whose play the world model learns first")
        }
        (true, 1, Some(_)) => bail!("--expert is for --scheme 2"),
        _ => {}
    }
    let device = device(&args.device)?;
    let plugin = super::load(&args.game.plugin, search)?;
    let applied = super::apply_scenario(&plugin, &args.game, args.opponent.as_ref(), None)?;
    for line in &applied.overridden {
        eprintln!("{line}");
    }
    let (options, opponent, seat, scenario) = (
        applied.options,
        applied.opponent,
        applied.seat,
        applied.scenario,
    );
    if seat != 0 {
        bail!("--scenario: its on_init seats the agent in slot {seat}; training plays slot 0");
    }
    let players = player_count(&plugin, &options)?;
    let opponent = match (players, &opponent) {
        (1, Some(_)) => bail!("--opponent: `{}` is a one-player game", plugin.name()),
        (1, None) => None,
        (_, o) => Some(resolve(&plugin, o.as_deref().unwrap_or("random")).context("--opponent")?),
    };
    let lineup: Vec<String> = (0..players)
        .map(|i| match (&opponent, i) {
            (_, 0) | (None, _) | (Some(SlotAgent::Host(_)), _) => "host".to_owned(),
            (Some(SlotAgent::Bridge(b)), _) => b.clone(),
            (Some(SlotAgent::External), _) => "external".to_owned(),
            (Some(SlotAgent::Checkpoint(p)), _) => {
                format!("unsupported checkpoint opponent {p}")
            }
        })
        .collect();
    if let Some(SlotAgent::Checkpoint(p)) = &opponent {
        bail!("--opponent {p}: training against a checkpoint is not supported yet");
    }
    let expert = match &args.expert {
        Some(name) => Some(resolve(&plugin, name).context("--expert")?),
        None => None,
    };
    let mut config = serde_json::json!({
        "players": lineup,
        "auto_reset": false,
        "options": options,
    });
    if let Some(SlotAgent::Bridge(bot)) = &expert {
        let stand_ins: Vec<Option<&str>> = (0..players)
            .map(|i| (i == 0).then_some(bot.as_str()))
            .collect();
        config["stand_ins"] = serde_json::json!(stand_ins);
    }
    let mut envs: Vec<Box<dyn VecEnv + Send>> = Vec::new();
    for _ in 0..args.threads {
        let pool = Pool::create(&plugin, &config, args.envs as usize)?;
        // Each worker its own Lua state, configured as the first one was.
        let lua = match &scenario {
            None => None,
            Some(sc) => {
                let mut setup = sc.setup.clone();
                Some(crate::scenario::configure(
                    &sc.path,
                    sc.limits,
                    plugin.name(),
                    &mut setup,
                )?)
            }
        };
        let env = PoolEnv::over(ScenarioPool::new(pool, lua)?);
        envs.push(match &opponent {
            Some(SlotAgent::Host(name)) if players == 2 => {
                Box::new(Versus::new(Box::new(env), make_host_agent(name))?)
            }
            Some(SlotAgent::Host(_)) => {
                bail!("--opponent: host agents can train against two-player games only")
            }
            _ => Box::new(env),
        });
    }
    let cfg = TrainConfig {
        steps: args.steps,
        seed: args.seed,
        device,
        hyper: args.hyper.iter().cloned().collect(),
        checkpoint_every: args.checkpoint_every,
        eval_every: args.eval_every,
        resume: args.resume,
    };
    let stop = Arc::new(AtomicBool::new(false));
    {
        // The first Ctrl-C asks the run to save and stop; a second one ends the process.
        let stop = Arc::clone(&stop);
        ctrlc::set_handler(move || {
            if stop.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!("\ninterrupted: saving a checkpoint before stopping (Ctrl-C again to quit)");
        })
        .context("cannot install the Ctrl-C handler")?;
    }
    let bar = if args.json {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(args.steps);
        b.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} env steps · {msg}",
            )
            .expect("valid template"),
        );
        b
    };
    let mut hooks = BarHooks {
        bar: bar.clone(),
        stop,
    };
    let expert = match &expert {
        None => None,
        Some(e) => Some(expert_agent(e, envs[0].spec(), device)?),
    };
    let summary = train_with_expert(algo, envs, &cfg, expert, &args.out, &mut hooks)?;
    bar.finish_and_clear();
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        let p = &summary.last;
        println!(
            "{} on {} ({}) · {} env steps in {:.1} s ({:.0} steps/s){}",
            summary.algorithm,
            plugin.name(),
            summary.device,
            p.env_steps,
            p.wall_s,
            p.steps_per_s,
            if summary.interrupted {
                " · interrupted, saved"
            } else {
                ""
            }
        );
        println!(
            "  last window: return {:.3} · win rate {:.1}% · cost {:.3} · cumulative cost {:.1}",
            p.mean_return,
            100.0 * p.win_rate,
            p.mean_cost,
            p.cumulative_cost
        );
        println!("  final checkpoint: {}", summary.final_checkpoint.display());
        println!(
            "  play it: bot-host play --plugin {} --agent {} ...",
            plugin.name(),
            args.out.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}
