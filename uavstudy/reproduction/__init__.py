"""The reproduction summary (chapter 8): the verdict policy, the claims and the verdict table.

* :mod:`~uavstudy.reproduction.policy`: the rules, stated once, before any number;
* :mod:`~uavstudy.reproduction.table`: the verdict table, its file and its rendering;
* :mod:`~uavstudy.reproduction.prediction_verdicts`: the claims of sections 2, 3.2, 4 and 4.1,
  from the records of chapters 2 and 3;
* :mod:`~uavstudy.reproduction.icdab_verdicts`: the claims of the abstract, section 1 and
  section 4.2 (ICDAB), on the evidence of :mod:`~uavstudy.reproduction.swarm_evidence`;
* :mod:`~uavstudy.reproduction.findings`: the findings of the chapters beyond the paper
  (every ``NN_findings.json``), and the headline record of the book's front page.
"""
from .findings import FINDING_FIELDS
from .findings import beside_claims
from .findings import findings_markdown
from .findings import read_findings
from .findings import write_summary_findings
from .icdab_verdicts import icdab_claims
from .swarm_evidence import IcdabEvidence
from .swarm_evidence import icdab_evidence
from .policy import ACCIDENT_DECADES
from .policy import BY_CONSTRUCTION
from .policy import KINDS
from .policy import MAJORITY
from .policy import POLICY
from .policy import RANGE_PERCENTILES
from .policy import TRAINING_RESOLUTION_M2
from .policy import TOLERANCES
from .policy import VERDICTS
from .policy import agrees
from .policy import best_of
from .policy import clip_floor
from .policy import comparison_verdict
from .policy import decades
from .policy import interval_verdict
from .policy import percentile_of
from .policy import policy_markdown
from .policy import policy_table
from .policy import property_verdict
from .policy import ranking_verdict
from .policy import smape_verdict
from .policy import spearman_interval
from .policy import value_verdict
from .policy import verdict
from . import policy
from .prediction_verdicts import CONCLUSIONS
from .prediction_verdicts import prediction_claims
from .prediction_verdicts import sensitivity_summary
from .table import CONTRIBUTIONS
from .table import COUNTED_LEVELS
from .table import LEVELS
from .table import NUMERIC_COLUMNS
from .table import QUANTITIES
from .table import VERDICT_COLUMNS
from .table import Claim
from .table import by_section
from .table import comparison_numbers
from .table import contribution_of
from .table import counts_by_contribution
from .table import rule_numbers
from .table import verdict_counts
from .table import verdict_markdown
from .table import verdict_table
from .table import write_verdicts

__all__ = [
    "ACCIDENT_DECADES",
    "BY_CONSTRUCTION",
    "CONCLUSIONS",
    "CONTRIBUTIONS",
    "COUNTED_LEVELS",
    "FINDING_FIELDS",
    "KINDS",
    "LEVELS",
    "NUMERIC_COLUMNS",
    "MAJORITY",
    "POLICY",
    "QUANTITIES",
    "RANGE_PERCENTILES",
    "TRAINING_RESOLUTION_M2",
    "TOLERANCES",
    "VERDICTS",
    "VERDICT_COLUMNS",
    "Claim",
    "IcdabEvidence",
    "agrees",
    "beside_claims",
    "by_section",
    "comparison_numbers",
    "best_of",
    "clip_floor",
    "comparison_verdict",
    "contribution_of",
    "counts_by_contribution",
    "decades",
    "findings_markdown",
    "icdab_claims",
    "icdab_evidence",
    "interval_verdict",
    "percentile_of",
    "policy_markdown",
    "policy_table",
    "prediction_claims",
    "property_verdict",
    "ranking_verdict",
    "read_findings",
    "rule_numbers",
    "sensitivity_summary",
    "smape_verdict",
    "spearman_interval",
    "value_verdict",
    "verdict",
    "verdict_counts",
    "verdict_markdown",
    "verdict_table",
    "write_summary_findings",
    "write_verdicts",
]
