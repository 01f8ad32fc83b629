#pragma once
/// The core is header-only: include a header and call its functions. Its heaviest functions (the
/// coordinate kernels, bind, the streaming binds, the cage generator, the file readers and writers,
/// the pose fitter) can instead be compiled once, into a library, so that every translation unit that
/// calls them does not compile them again:
///
///   - a build that defines CAGELAB_PRECOMPILED sees only their declarations, and links the library of
///     core/precompiled/*.cpp (CMake: cagelab::core_precompiled, which defines it for its users);
///   - each file of core/precompiled/ defines CAGELAB_COMPILE_<HEADER> for the headers whose
///     definitions it holds, before including them.
///
/// The functions are marked CAGELAB_INLINE: `inline` in the header-only core, nothing when
/// precompiled. Each header gathers their definitions at its end, under
/// `#if !defined(CAGELAB_PRECOMPILED) || defined(CAGELAB_COMPILE_<HEADER>)`.
#ifdef CAGELAB_PRECOMPILED
#define CAGELAB_INLINE
#else
#define CAGELAB_INLINE inline
#endif
