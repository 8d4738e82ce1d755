//! One module per subcommand; `run` dispatches.

mod check;
mod list;
mod play;
mod render;
pub(crate) mod replay;
mod serve;
#[cfg(feature = "learn")]
mod train;
mod view;

use std::process::ExitCode;
use std::sync::Arc;

use anyhow::bail;

use crate::cli::{Cli, Command};
use crate::plugin::{Plugin, SearchPath, find_plugin};

pub use check::check_plugin;

pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    let search = SearchPath::new(&cli.plugin_dirs);
    match cli.command {
        Some(Command::List(args)) => list::run(&search, &args),
        Some(Command::Check(args)) => check::run(&search, &args),
        Some(Command::Play(args)) => play::run(&search, &args),
        Some(Command::Serve(args)) => serve::run(&search, &args),
        Some(Command::Replay(args)) => replay::run(&search, &args),
        Some(Command::Render(args)) => render::run(&search, &args),
        Some(Command::View(args)) => view::run(search.clone(), &args),
        #[cfg(feature = "learn")]
        Some(Command::Train(args)) => train::run(&search, &args),
        #[cfg(not(feature = "learn"))]
        Some(Command::Train(_)) => bail!(
            "train: this bot-host was built without the `learn` feature (no libtorch); build \
             it with default features to train"
        ),
        None => bail!("nothing to do: give a subcommand, or --plugin P to play (see --help)"),
    }
}

/// What a game runs with once the `--scenario` (if any) has had its say.
#[derive(Debug, Clone)]
pub struct Applied {
    pub options: serde_json::Value,
    pub opponent: Option<String>,
    pub seat: usize,
    /// What each worker needs to load the scenario itself.
    pub scenario: Option<crate::runner::ScenarioSetup>,
    /// One line per scenario setting an explicit flag overrode (printed to stderr).
    pub overridden: Vec<String>,
}

/// Bridge options, opponent and seat after the `--scenario`'s `on_init` changed the defaults.
///
/// An explicit flag always wins over the scenario: `--opponent`, `--seat`, `--map` and every
/// `--option KEY=VALUE` the user gave keep their value whatever `on_init` sets, and each such
/// override is reported (a note names the flag, the scenario's value and the one kept). What
/// the user left unset, the scenario decides.
pub fn apply_scenario(
    plugin: &Plugin,
    game: &crate::cli::GameArgs,
    opponent: Option<&String>,
    seat: Option<usize>,
) -> anyhow::Result<Applied> {
    let options = game.options_json();
    let Some(spec) = &game.scenario else {
        return Ok(Applied {
            options,
            opponent: opponent.cloned(),
            seat: seat.unwrap_or(0),
            scenario: None,
            overridden: Vec::new(),
        });
    };
    let path = crate::scenario::resolve(spec, Some(plugin.name()))?;
    let mut setup = bot_host_scenario::BridgeSetup {
        map: game.map.clone(),
        options: options.as_object().cloned().unwrap_or_default(),
        opponent: opponent.cloned(),
        agent_seat: Some(seat.unwrap_or(0)),
    };
    setup.options.remove("map");
    let initial = setup.clone();
    let limits = game.scenario_limits();
    crate::scenario::configure(&path, limits, plugin.name(), &mut setup)?;
    let name = path.display();
    let mut overridden = Vec::new();
    // The scenario's value of a setting the user gave explicitly, when it differs.
    let mut note = |flag: &str, theirs: Option<String>, ours: String| {
        if theirs.as_ref().is_some_and(|t| *t != ours) {
            overridden.push(format!(
                "note: {flag} {ours} overrides the scenario's {} ({name} on_init)",
                theirs.unwrap_or_default()
            ));
        }
    };
    if let Some(o) = opponent {
        note("--opponent", setup.opponent.replace(o.clone()), o.clone());
    }
    if let Some(s) = seat {
        let theirs = setup.agent_seat.replace(s).map(|t| t.to_string());
        note("--seat", theirs, s.to_string());
    }
    if let Some(m) = &game.map {
        note("--map", setup.map.replace(m.clone()), m.clone());
    }
    let explicit = options.as_object().into_iter().flatten();
    for (key, value) in explicit.filter(|(k, _)| *k != "map") {
        let theirs = setup.options.insert(key.clone(), value.clone());
        note(
            "--option",
            theirs.map(|v| format!("{key}={v}")),
            format!("{key}={value}"),
        );
    }
    let mut options = serde_json::Value::Object(setup.options.clone());
    if let Some(map) = &setup.map {
        options["map"] = map.as_str().into();
    }
    Ok(Applied {
        options,
        opponent: setup.opponent.clone(),
        seat: setup.agent_seat.unwrap_or(0),
        scenario: Some(crate::runner::ScenarioSetup {
            path,
            limits,
            setup: initial,
        }),
        overridden,
    })
}

/// Find and load `--plugin`.
pub fn load(spec: &str, search: &SearchPath) -> anyhow::Result<Arc<Plugin>> {
    let path = find_plugin(spec, search)?;
    Ok(Plugin::load(&path)?)
}
