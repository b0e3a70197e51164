"""The feasibility projection: the OCP and its acceptance (ocp), its QP / SQP solver (qp), the CasADi reference
(casadi_ref) and the escape fallback (escape)."""
