//! A student's loop may never end (`while (true) {}`, or `i--` where `i++` was meant), and a
//! GPU that runs it hangs the program that drew it. So every loop of a lab shader is given
//! one shared budget: a private counter per invocation (per vertex, per fragment), counted
//! up at the top of each iteration of any loop; once it reaches [`LOOP_BUDGET`], every loop
//! breaks. A frame's work is then bounded by the budget times its invocations, whatever the
//! shader does. A loop that cannot exit at all is refused before it runs
//! ([`endless_loop`]), with its line.
//!
//! The rewrite is made on naga's IR after validation, so it sees every loop the front end
//! produced (`for`, `while`, `do`), in every function.

use naga::{
    AddressSpace, BinaryOperator, Block, Expression, Function, GlobalVariable, Handle, Literal,
    Module, Range, Scalar, Span, Statement, Type, TypeInner,
};

/// The loop iterations one invocation may run, all loops together. The lab's shaders loop
/// over at most 8 lights; a runaway loop costs this many iterations per pixel at most.
pub const LOOP_BUDGET: u32 = 1024;

const COUNTER_NAME: &str = "shadelab_loop_iterations";

/// Gives every loop of `module` the shared budget; returns how many loops there were.
pub fn bound_loops(module: &mut Module) -> usize {
    let loops: usize = module
        .functions
        .iter()
        .map(|(_, f)| count_loops(&f.body))
        .chain(
            module
                .entry_points
                .iter()
                .map(|e| count_loops(&e.function.body)),
        )
        .sum();
    if loops == 0 {
        return 0;
    }
    let u32_type = module.types.insert(
        Type {
            name: None,
            inner: TypeInner::Scalar(Scalar::U32),
        },
        Span::UNDEFINED,
    );
    let zero = module
        .global_expressions
        .append(Expression::Literal(Literal::U32(0)), Span::UNDEFINED);
    let counter = module.global_variables.append(
        GlobalVariable {
            name: Some(COUNTER_NAME.into()),
            space: AddressSpace::Private,
            binding: None,
            ty: u32_type,
            init: Some(zero),
            memory_decorations: Default::default(),
        },
        Span::UNDEFINED,
    );
    for (_, function) in module.functions.iter_mut() {
        bound_function(function, counter);
    }
    for entry in &mut module.entry_points {
        bound_function(&mut entry.function, counter);
    }
    loops
}

fn count_loops(block: &Block) -> usize {
    block
        .iter()
        .map(|statement| match statement {
            Statement::Loop {
                body, continuing, ..
            } => 1 + count_loops(body) + count_loops(continuing),
            Statement::Block(inner) => count_loops(inner),
            Statement::If { accept, reject, .. } => count_loops(accept) + count_loops(reject),
            Statement::Switch { cases, .. } => cases.iter().map(|c| count_loops(&c.body)).sum(),
            _ => 0,
        })
        .sum()
}

fn bound_function(function: &mut Function, counter: Handle<GlobalVariable>) {
    let mut body = std::mem::take(&mut function.body);
    bound_block(&mut body, function, counter);
    function.body = body;
}

fn bound_block(block: &mut Block, function: &mut Function, counter: Handle<GlobalVariable>) {
    for (statement, _) in block.span_iter_mut() {
        match statement {
            Statement::Loop {
                body, continuing, ..
            } => {
                bound_block(body, function, counter);
                bound_block(continuing, function, counter);
                let guard = budget_guard(function, counter);
                body.splice(0..0, guard);
            }
            Statement::Block(inner) => bound_block(inner, function, counter),
            Statement::If { accept, reject, .. } => {
                bound_block(accept, function, counter);
                bound_block(reject, function, counter);
            }
            Statement::Switch { cases, .. } => {
                for case in cases {
                    bound_block(&mut case.body, function, counter);
                }
            }
            _ => {}
        }
    }
}

/// `if (counter >= LOOP_BUDGET) { break; } counter = counter + 1u;` in `function`'s
/// expressions.
fn budget_guard(function: &mut Function, counter: Handle<GlobalVariable>) -> Block {
    let expressions = &mut function.expressions;
    let pointer = expressions.append(Expression::GlobalVariable(counter), Span::UNDEFINED);
    let budget = expressions.append(
        Expression::Literal(Literal::U32(LOOP_BUDGET)),
        Span::UNDEFINED,
    );
    let one = expressions.append(Expression::Literal(Literal::U32(1)), Span::UNDEFINED);
    let count = expressions.append(Expression::Load { pointer }, Span::UNDEFINED);
    let spent = expressions.append(
        Expression::Binary {
            op: BinaryOperator::GreaterEqual,
            left: count,
            right: budget,
        },
        Span::UNDEFINED,
    );
    let next = expressions.append(
        Expression::Binary {
            op: BinaryOperator::Add,
            left: count,
            right: one,
        },
        Span::UNDEFINED,
    );
    let mut guard = Block::new();
    guard.push(
        Statement::Emit(Range::new_from_bounds(count, next)),
        Span::UNDEFINED,
    );
    guard.push(
        Statement::If {
            condition: spent,
            accept: Block::from_vec(vec![Statement::Break]),
            reject: Block::new(),
        },
        Span::UNDEFINED,
    );
    guard.push(
        Statement::Store {
            pointer,
            value: next,
        },
        Span::UNDEFINED,
    );
    guard
}

/// The first loop that can never exit (no `break`, `return` or `discard` that can run, and
/// no exit condition), with its span and the message for the student.
#[must_use]
pub fn endless_loop(module: &Module) -> Option<(Span, String)> {
    let functions = module
        .functions
        .iter()
        .map(|(_, f)| f)
        .chain(module.entry_points.iter().map(|e| &e.function));
    for function in functions {
        if let Some(span) = find_endless(&function.body, function) {
            return Some((
                span,
                "this loop never ends: nothing in it can break out of it or return, so the \
                 GPU would run it forever (give it a condition that becomes false, or a `break`)"
                    .into(),
            ));
        }
    }
    None
}

fn find_endless(block: &Block, function: &Function) -> Option<Span> {
    for (statement, span) in block.span_iter() {
        let found = match statement {
            Statement::Loop {
                body,
                continuing,
                break_if,
            } => {
                let exits = break_if.is_some_and(|c| !is_literal_bool(function, c, false))
                    || can_leave(body, function, true)
                    || can_leave(continuing, function, true);
                if exits {
                    find_endless(body, function).or_else(|| find_endless(continuing, function))
                } else {
                    Some(*span)
                }
            }
            Statement::Block(inner) => find_endless(inner, function),
            Statement::If { accept, reject, .. } => {
                find_endless(accept, function).or_else(|| find_endless(reject, function))
            }
            Statement::Switch { cases, .. } => {
                cases.iter().find_map(|c| find_endless(&c.body, function))
            }
            _ => None,
        };
        if found.is_some() {
            return found;
        }
    }
    None
}

/// Whether `block` can leave the loop it is the body of: a reachable `break` at this loop's
/// level (`at_loop_level`: not inside a nested loop or switch), or a `return` or `discard`
/// anywhere.
fn can_leave(block: &Block, function: &Function, at_loop_level: bool) -> bool {
    block.iter().any(|statement| match statement {
        Statement::Break => at_loop_level,
        Statement::Return { .. } | Statement::Kill => true,
        Statement::Block(inner) => can_leave(inner, function, at_loop_level),
        Statement::If {
            condition,
            accept,
            reject,
        } => {
            (!is_literal_bool(function, *condition, false)
                && can_leave(accept, function, at_loop_level))
                || (!is_literal_bool(function, *condition, true)
                    && can_leave(reject, function, at_loop_level))
        }
        Statement::Switch { cases, .. } => {
            cases.iter().any(|c| can_leave(&c.body, function, false))
        }
        Statement::Loop {
            body, continuing, ..
        } => can_leave(body, function, false) || can_leave(continuing, function, false),
        _ => false,
    })
}

/// Whether `expression` is the constant `value` (after the front end's constant folding;
/// `!true` is folded to `false`).
fn is_literal_bool(function: &Function, expression: Handle<Expression>, value: bool) -> bool {
    match function.expressions[expression] {
        Expression::Literal(Literal::Bool(b)) => b == value,
        Expression::Unary {
            op: naga::UnaryOperator::LogicalNot,
            expr,
        } => is_literal_bool(function, expr, !value),
        _ => false,
    }
}
