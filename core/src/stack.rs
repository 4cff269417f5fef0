//! Room for the recursion of the pipeline.
//!
//! The spec's parse (syn), its check, the expansion, the emitter and prettyplease each recurse
//! once per level of an expression, and a build script runs unoptimized, where the frames are
//! large: the emitter's alone take some 17 KB a level. A spawned thread's default 2 MiB held
//! about 110 levels, the main thread's 8 MiB about 470. The pipeline runs on threads with
//! [`STACK`] instead, and the spec's check rejects deeper nesting than it has room for
//! ([`crate::check::limits::MAX_NESTING`], [`crate::check::limits::MAX_DEPTH`]) with an error at its place.

/// The stack of the threads the pipeline runs on: reserved, not used; the pages a run
/// touches are.
pub const STACK: usize = 64 << 20;

/// Runs `f` on a thread with [`STACK`], or on this one if no thread can be made.
pub fn on_big_stack<T: Send>(f: impl Fn() -> T + Sync) -> T {
    std::thread::scope(|s| {
        match std::thread::Builder::new()
            .stack_size(STACK)
            .spawn_scoped(s, &f)
        {
            Ok(t) => t.join().unwrap_or_else(|p| std::panic::resume_unwind(p)),
            Err(_) => f(),
        }
    })
}
