//! The seven PySC2 mini-games (docs/sc2.md §2.4): their map paths under
//! `<SC2>/Maps/mini_games/` and which scripted baseline plays each.

/// A PySC2 mini-game. The reward is the change in `score.score`, the curriculum score the
/// map's triggers keep; the map's own timer ends the episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MiniGame {
    MoveToBeacon,
    CollectMineralShards,
    FindAndDefeatZerglings,
    DefeatRoaches,
    DefeatZerglingsAndBanelings,
    CollectMineralsAndGas,
    BuildMarines,
}

impl MiniGame {
    pub const ALL: [MiniGame; 7] = [
        MiniGame::MoveToBeacon,
        MiniGame::CollectMineralShards,
        MiniGame::FindAndDefeatZerglings,
        MiniGame::DefeatRoaches,
        MiniGame::DefeatZerglingsAndBanelings,
        MiniGame::CollectMineralsAndGas,
        MiniGame::BuildMarines,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MiniGame::MoveToBeacon => "MoveToBeacon",
            MiniGame::CollectMineralShards => "CollectMineralShards",
            MiniGame::FindAndDefeatZerglings => "FindAndDefeatZerglings",
            MiniGame::DefeatRoaches => "DefeatRoaches",
            MiniGame::DefeatZerglingsAndBanelings => "DefeatZerglingsAndBanelings",
            MiniGame::CollectMineralsAndGas => "CollectMineralsAndGas",
            MiniGame::BuildMarines => "BuildMarines",
        }
    }

    /// The map path relative to `<SC2>/Maps`.
    pub fn map_path(self) -> &'static str {
        match self {
            MiniGame::MoveToBeacon => "mini_games/MoveToBeacon.SC2Map",
            MiniGame::CollectMineralShards => "mini_games/CollectMineralShards.SC2Map",
            MiniGame::FindAndDefeatZerglings => "mini_games/FindAndDefeatZerglings.SC2Map",
            MiniGame::DefeatRoaches => "mini_games/DefeatRoaches.SC2Map",
            MiniGame::DefeatZerglingsAndBanelings => {
                "mini_games/DefeatZerglingsAndBanelings.SC2Map"
            }
            MiniGame::CollectMineralsAndGas => "mini_games/CollectMineralsAndGas.SC2Map",
            MiniGame::BuildMarines => "mini_games/BuildMarines.SC2Map",
        }
    }

    /// A mini-game by its name, or by a path ending in `<Name>.SC2Map`.
    pub fn from_name(s: &str) -> Option<MiniGame> {
        let stem = s
            .rsplit('/')
            .next()
            .unwrap_or(s)
            .trim_end_matches(".SC2Map");
        MiniGame::ALL.into_iter().find(|m| m.name() == stem)
    }
}
