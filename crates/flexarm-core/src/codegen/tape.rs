//! A recorded straight-line function: nodes in evaluation order and the output nodes.

use super::op::Op;

/// A straight-line function of `inputs` values: every node's operands come before it.
#[derive(Clone, Debug, PartialEq)]
pub struct Tape {
    ops: Vec<Op>,
    inputs: usize,
    outputs: Vec<u32>,
}

/// Counts of a tape's nodes by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TapeCounts {
    /// Input loads.
    pub inputs: usize,
    /// Distinct constants.
    pub constants: usize,
    /// Arithmetic (`+ - * /`, negation, fused multiply-add).
    pub arithmetic: usize,
    /// Calls of functions (sin, cos, ...).
    pub functions: usize,
}

impl Tape {
    /// The tape of `outputs` among `ops`, keeping only the nodes they depend on
    /// (renumbered in their order). Inputs are kept even when unused, so that input `i` is
    /// always node `i`.
    pub(super) fn pruned(ops: Vec<Op>, inputs: usize, outputs: &[u32]) -> Self {
        let mut live = vec![false; ops.len()];
        for &o in outputs {
            live[o as usize] = true;
        }
        for i in (0..ops.len()).rev() {
            if live[i] {
                for a in ops[i].operands() {
                    live[a as usize] = true;
                }
            }
        }
        let mut new_id = vec![u32::MAX; ops.len()];
        let mut kept = Vec::with_capacity(ops.len());
        // Inputs first, in input order.
        let mut input_nodes = vec![u32::MAX; inputs];
        for (i, op) in ops.iter().enumerate() {
            if let Op::Input(k) = op {
                input_nodes[*k as usize] = i as u32;
            }
        }
        for (k, &node) in input_nodes.iter().enumerate() {
            kept.push(Op::Input(k as u32));
            if node != u32::MAX {
                new_id[node as usize] = k as u32;
            }
        }
        for (i, op) in ops.iter().enumerate() {
            if live[i] && !matches!(op, Op::Input(_)) {
                new_id[i] = kept.len() as u32;
                kept.push(op.map(|a| new_id[a as usize]));
            }
        }
        let outputs = outputs.iter().map(|&o| new_id[o as usize]).collect();
        Self {
            ops: kept,
            inputs,
            outputs,
        }
    }

    /// The nodes in evaluation order (the first `inputs()` are the inputs).
    pub fn ops(&self) -> &[Op] {
        &self.ops
    }

    /// Number of inputs.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// The output nodes, in output order.
    pub fn outputs(&self) -> &[u32] {
        &self.outputs
    }

    /// Number of nodes, inputs and constants included.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the tape has no node at all.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// The nodes by kind.
    pub fn counts(&self) -> TapeCounts {
        let mut c = TapeCounts::default();
        for op in &self.ops {
            match op {
                Op::Input(_) => c.inputs += 1,
                Op::Const(_) => c.constants += 1,
                Op::Unary(..) | Op::Binary(..) => c.functions += 1,
                _ => c.arithmetic += 1,
            }
        }
        c
    }

    /// Evaluates the tape at `x` into `out`, using `scratch` (one value per node, grown
    /// when too short) for the intermediate values.
    ///
    /// # Panics
    /// If `x` or `out` is shorter than the tape's inputs or outputs.
    pub fn eval_with(&self, x: &[f64], out: &mut [f64], scratch: &mut Vec<f64>) {
        assert!(x.len() >= self.inputs && out.len() >= self.outputs.len());
        scratch.clear();
        scratch.reserve(self.ops.len());
        for op in &self.ops {
            let v = op.eval(scratch, x);
            scratch.push(v);
        }
        for (o, &node) in out.iter_mut().zip(&self.outputs) {
            *o = scratch[node as usize];
        }
    }

    /// The outputs at `x` (allocates; see [`eval_with`](Self::eval_with)).
    pub fn eval(&self, x: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.outputs.len()];
        self.eval_with(x, &mut out, &mut Vec::new());
        out
    }
}
