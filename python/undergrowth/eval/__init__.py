"""Evaluation against truth and against peers (``undergrowth eval``).

```python
from undergrowth import eval as ugeval

spec = ugeval.source_spec("../shared/data/semantickitti/sequences/00", frames="0:2")
results = ugeval.evaluate([spec])          # one task per source; workers=, ray=
report = ugeval.pooled(results)            # scores per system, pooled and per source
```

``truth`` maps dataset labels to categories, ``metrics`` counts and scores, ``systems`` wraps
ours, Patchwork++ and the naive grid, ``runner`` drives them, ``report`` writes the tables.
"""

from undergrowth.eval.metrics import Counts, Prediction, Scope, count, prf, scores
from undergrowth.eval.runner import (
    SourceResult,
    SourceSpec,
    evaluate,
    evaluate_source,
    map_bands,
    object_scores,
    pooled,
    source_spec,
    timing,
)
from undergrowth.eval.truth import Truth, rellis_truth, semantickitti_truth, sim_truth

__all__ = [
    "Counts",
    "Prediction",
    "Scope",
    "SourceResult",
    "SourceSpec",
    "Truth",
    "count",
    "evaluate",
    "evaluate_source",
    "map_bands",
    "object_scores",
    "pooled",
    "prf",
    "rellis_truth",
    "scores",
    "semantickitti_truth",
    "sim_truth",
    "source_spec",
    "timing",
]
