"""``hydra/sweeper=union``: a multirun that is the union of several cartesian sweeps.

Hydra's basic sweeper runs the cartesian product of its ``params``; an experiment that compares a swept
planner with fixed ones (Fig. 4: SoGuDiff's prox axis on nine values, then ten baselines without a style)
is a union of two such products.  ``union`` lists them; ``params`` and the command line's overrides are
added to every part (the command line wins over a part on the same key, as with the basic sweeper)::

    defaults:
      - override /hydra/sweeper: union
    hydra:
      sweeper:
        union:
          - {planner: sogudiff, planner.style.prox: "-1.0,0.0,1.0"}
          - {planner: "orca,sfm"}

With ``union`` empty it is the basic sweeper.
"""

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Optional

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.config_store import ConfigStore
from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import OmegaConf


@dataclass
class UnionSweeperConf:
    _target_: str = "hydra_plugins.sogudiff_bench_sweeper.union_sweeper.UnionSweeper"
    max_batch_size: Optional[int] = None
    params: Optional[Dict[str, Any]] = None
    union: List[Dict[str, Any]] = field(default_factory=list)


ConfigStore.instance().store(group="hydra/sweeper", name="union", node=UnionSweeperConf,
                             provider="sogudiff-bench")


def union_jobs(parts: List[Dict[str, Any]], params: Optional[Dict[str, Any]], arguments: List[str],
               parser: OverridesParser) -> List[List[str]]:
    """The override lists of every job: for each part, the cartesian product of ``params``, the part and
    ``arguments`` (later keys replace earlier ones); the parts one after another."""
    jobs: List[List[str]] = []
    for part in parts or [{}]:
        merged = {**(params or {}), **(part or {})}
        texts = [f"{k}={v}" for k, v in merged.items()] + list(arguments)
        (batch,) = BasicSweeper.split_arguments(parser.parse_overrides(texts), None)
        jobs += batch
    return jobs


class UnionSweeper(BasicSweeper):
    def __init__(self, max_batch_size: Optional[int], params: Optional[Dict[str, Any]] = None,
                 union: Optional[List[Dict[str, Any]]] = None) -> None:
        super().__init__(max_batch_size=max_batch_size, params=params)
        self.union = [dict(p) for p in (union or [])]

    def sweep(self, arguments: List[str]) -> Any:
        """BasicSweeper.sweep with the union's jobs."""
        assert self.config is not None and self.launcher is not None and self.hydra_context is not None
        parser = OverridesParser.create(config_loader=self.hydra_context.config_loader)
        jobs = union_jobs(self.union, self.params, arguments, parser)
        self.overrides = list(self.split_overrides_to_chunks(jobs, self.max_batch_size))
        sweep_dir = Path(self.config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        OmegaConf.save(self.config, sweep_dir / "multirun.yaml")
        returns = []
        initial_job_idx = 0
        while not self.is_done():
            batch = self.get_job_batch()
            self.validate_batch_is_legal(batch)
            results = self.launcher.launch(batch, initial_job_idx=initial_job_idx)
            for r in results:
                _ = r.return_value  # raises where a job failed
            initial_job_idx += len(batch)
            returns.append(results)
        return returns
