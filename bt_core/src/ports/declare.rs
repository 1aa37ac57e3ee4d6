//! [`crate::leaf_ports!`]: a leaf's ports declared once.

use crate::value::{PortValue, Value};

/// A port's default as a [`Value`] of the port's own Rust type `T`, so that a default of
/// another type does not compile. Used by [`crate::leaf_ports!`].
#[doc(hidden)]
pub fn default_value<T: PortValue, D: Into<T>>(d: D) -> Value {
    d.into().into_value()
}

/// Declare a leaf's ports once. From the declaration come the manifest's [`PortSpec`]s,
/// a struct of typed handles with a `bind` that checks literals at load time, an accessor
/// per input port that reads it with its checks, and the docs.
///
/// ```text
/// bt_core::leaf_ports! {
///     /// PullTape's ports.
///     struct Ports {
///         /// Direction to pull along (world).
///         direction: in Arc<[f64]>, required, check(direction -> Vec3);
///         /// Length to pull out.
///         length_mm: in f64, required, unit("mm"), range(1.0..=1000.0);
///         /// Pulling speed.
///         speed_mm_s: in f64 = 20.0, unit("mm/s"), range(1.0..=100.0);
///         /// The tape's pull at the end.
///         tension: out f64, unit("N");
///     }
/// }
/// ```
///
/// Each port is `name: in|out|inout Type`, its default after `=`, then options:
/// - `required`: the tree file must set it; `optional`: its accessor gives `None` when it
///   is unset; `if_written`: `None` also while its key holds nothing yet. Any other input
///   reads as its value (its default when the file leaves it out);
/// - `unit("mm")`: the unit of its numbers;
/// - `range(..)`: the numbers it accepts, a [`Range`] or `lo..=hi` / `lo..`;
/// - `choices(NAMES)`: the strings it accepts, an array;
/// - `check(f -> U)`: `f: fn(&Type) -> Result<U, String>` turns a value into a `U` or
///   says why not (vectors, unit vectors); the accessor returns the `U`;
/// - `renamed_from("length", "m", 1000.0)`: the port's former name, its former unit and
///   what a number in it is multiplied by to be in the port's unit: a tree that still
///   uses the old name fails to load, told the new name and the conversion.
///
/// The port's type in the manifest is `Type`'s [`PortValue::TYPE`] and its doc is the
/// doc comment. The struct gets `specs()` (the manifest's ports, in order), `bind(p)` (the
/// handles; a literal out of range, not one of the choices or refused by `check` is a
/// load error at its place in the file) and, for each input, a method of the port's name
/// that reads it: a blackboard value the port refuses is a `port` failure naming it.
/// Outputs are written with [`Ctx::set`]`(&ports.name, value)`.
///
/// [`PortSpec`]: crate::PortSpec
/// [`Range`]: crate::Range
/// [`PortValue::TYPE`]: crate::PortValue::TYPE
/// [`Ctx::set`]: crate::Ctx::set
#[macro_export]
macro_rules! leaf_ports {
    (
        $(#[$meta:meta])*
        $vis:vis struct $Name:ident {
            $(
                $(#[doc = $doc:literal])+
                $port:ident : $dir:tt $ty:ty $(= $default:expr)? $(, $opt:ident $(($($arg:tt)*))?)* ;
            )*
        }
    ) => {
        $(#[$meta])*
        $vis struct $Name {
            $(
                $(#[doc = $doc])+
                $vis $port: $crate::leaf_ports!(@handle $dir $ty),
            )*
        }

        impl $Name {
            /// Every port's declaration, in order: the ports of the node's manifest.
            $vis fn specs() -> ::std::vec::Vec<$crate::PortSpec> {
                ::std::vec![$(
                    $crate::leaf_ports!(@canon spec (
                        $crate::PortSpec::new(
                            stringify!($port),
                            $crate::leaf_ports!(@direction $dir),
                            <$ty as $crate::PortValue>::TYPE,
                            concat!($($doc),+).trim(),
                        ) $(.default($crate::ports::default_value::<$ty, _>($default)))?
                    ) [] [] [] [] [] [] []; $($opt $(($($arg)*))?)*)
                ),*]
            }

            /// Bind every port as the tree file gives it. A literal the port does not
            /// accept is an error here, when the tree is loaded.
            $vis fn bind(
                p: &$crate::PortBindings<'_>,
            ) -> ::core::result::Result<Self, $crate::BuildError> {
                ::core::result::Result::Ok(Self {
                    $(
                        $port: $crate::leaf_ports!(@canon bind (p $dir $port $ty)
                            [] [] [] [] [] [] []; $($opt $(($($arg)*))?)*),
                    )*
                })
            }

            $(
                $crate::leaf_ports!(@canon read ([$vis] $dir $port $ty)
                    [] [] [] [] [] [] []; $($opt $(($($arg)*))?)*);
            )*
        }
    };

    (@handle in $ty:ty) => { $crate::Input<$ty> };
    (@handle out $ty:ty) => { $crate::Output<$ty> };
    (@handle inout $ty:ty) => { $crate::InOut<$ty> };
    (@direction in) => { $crate::PortDirection::In };
    (@direction out) => { $crate::PortDirection::Out };
    (@direction inout) => { $crate::PortDirection::InOut };

    // One port's options, folded into [required] [optional | if_written] [unit] [range]
    // [choices] [check] [renamed_from], then handed to `@spec`, `@bind` or `@read`.
    (@canon $then:ident $ctx:tt $req:tt $opt:tt $unit:tt $range:tt $choices:tt $check:tt $was:tt; ) => {
        $crate::leaf_ports!{@$then $ctx $req $opt $unit $range $choices $check $was}
    };
    (@canon $then:ident $ctx:tt [] $opt:tt $unit:tt $range:tt $choices:tt $check:tt $was:tt;
        required $($rest:tt)*) => {
        $crate::leaf_ports!{@canon $then $ctx [required] $opt $unit $range $choices $check $was; $($rest)*}
    };
    (@canon $then:ident $ctx:tt $req:tt [] $unit:tt $range:tt $choices:tt $check:tt $was:tt;
        optional $($rest:tt)*) => {
        $crate::leaf_ports!{@canon $then $ctx $req [optional] $unit $range $choices $check $was; $($rest)*}
    };
    (@canon $then:ident $ctx:tt $req:tt [] $unit:tt $range:tt $choices:tt $check:tt $was:tt;
        if_written $($rest:tt)*) => {
        $crate::leaf_ports!{@canon $then $ctx $req [if_written] $unit $range $choices $check $was; $($rest)*}
    };
    (@canon $then:ident $ctx:tt $req:tt $opt:tt [] $range:tt $choices:tt $check:tt $was:tt;
        unit($unit:literal) $($rest:tt)*) => {
        $crate::leaf_ports!{@canon $then $ctx $req $opt [$unit] $range $choices $check $was; $($rest)*}
    };
    (@canon $then:ident $ctx:tt $req:tt $opt:tt $unit:tt [] $choices:tt $check:tt $was:tt;
        range($range:expr) $($rest:tt)*) => {
        $crate::leaf_ports!{@canon $then $ctx $req $opt $unit [$range] $choices $check $was; $($rest)*}
    };
    (@canon $then:ident $ctx:tt $req:tt $opt:tt $unit:tt $range:tt [] $check:tt $was:tt;
        choices($choices:expr) $($rest:tt)*) => {
        $crate::leaf_ports!{@canon $then $ctx $req $opt $unit $range [$choices] $check $was; $($rest)*}
    };
    (@canon $then:ident $ctx:tt $req:tt $opt:tt $unit:tt $range:tt $choices:tt [] $was:tt;
        check($($f:ident)::+ -> $out:ty) $($rest:tt)*) => {
        $crate::leaf_ports!{@canon $then $ctx $req $opt $unit $range $choices [$($f)::+ => $out] $was; $($rest)*}
    };
    (@canon $then:ident $ctx:tt $req:tt $opt:tt $unit:tt $range:tt $choices:tt $check:tt [];
        renamed_from($name:literal, $old:literal, $factor:expr) $($rest:tt)*) => {
        $crate::leaf_ports!{@canon $then $ctx $req $opt $unit $range $choices $check [$name, $old, $factor]; $($rest)*}
    };
    (@canon $then:ident $ctx:tt $req:tt $opt:tt $unit:tt $range:tt $choices:tt $check:tt $was:tt;
        $bad:ident $($rest:tt)*) => {
        ::core::compile_error!(::core::concat!(
            "port option `", ::core::stringify!($bad),
            "` is unknown, given twice, or contradicts another: use required, optional, \
             if_written, unit(..), range(..), choices(..), check(f -> Type) or \
             renamed_from(\"old\", \"old unit\", factor)"
        ))
    };

    // The manifest entry.
    (@spec ($spec:expr) [$($req:ident)?] $opt:tt [$($unit:literal)?] [$($range:expr)?]
        [$($choices:expr)?] $check:tt [$($name:literal, $old:literal, $factor:expr)?]) => {
        $spec $(.$req())? $(.unit($unit))? $(.range($range))? $(.choices(&$choices))?
            $(.renamed_from($name, $old, $factor))?
    };

    // The handle, bound.
    (@bind ($p:ident in $port:ident $ty:ty) $req:tt $opt:tt $unit:tt $range:tt $choices:tt [] $was:tt) => {
        $p.input::<$ty>(::core::stringify!($port))?
    };
    (@bind ($p:ident in $port:ident $ty:ty) $req:tt $opt:tt $unit:tt $range:tt $choices:tt
        [$f:path => $out:ty] $was:tt) => {
        $p.input_checked::<$ty, $out>(::core::stringify!($port), $f)?
    };
    (@bind ($p:ident out $port:ident $ty:ty) $req:tt [] [$($unit:tt)?] [] [] [] $was:tt) => {
        $p.output::<$ty>(::core::stringify!($port))?
    };
    (@bind ($p:ident out $port:ident $ty:ty) $($x:tt)*) => {
        ::core::compile_error!(::core::concat!(
            "output port `", ::core::stringify!($port),
            "` takes only required, unit(..) and renamed_from(..): nothing reads it"
        ))
    };
    (@bind ($p:ident inout $port:ident $ty:ty) $req:tt $opt:tt $unit:tt $range:tt $choices:tt
        $check:tt $was:tt) => {
        $crate::InOut {
            input: $crate::leaf_ports!(@bind ($p in $port $ty) $req $opt $unit $range $choices $check $was),
            output: $p.output::<$ty>(::core::stringify!($port))?,
        }
    };

    // The accessor of an input: named as the port, its type `Type`, `Option<Type>` for an
    // optional port, or the check's `U`.
    (@read ([$vis:vis] out $port:ident $ty:ty) $($x:tt)*) => {};
    (@read ([$vis:vis] $dir:tt $port:ident $ty:ty) $req:tt [] $unit:tt $range:tt $choices:tt [] $was:tt) => {
        #[doc = ::core::concat!("`", ::core::stringify!($port), "`, checked as declared.")]
        // A port may be read only when the node is built, or through its handle.
        #[allow(dead_code)]
        $vis fn $port<W: ?Sized>(
            &self,
            cx: &$crate::Ctx<'_, W>,
        ) -> ::core::result::Result<$ty, $crate::Failure> {
            cx.get(<_ as ::core::convert::AsRef<$crate::Input<$ty>>>::as_ref(&self.$port))
        }
    };
    (@read ([$vis:vis] $dir:tt $port:ident $ty:ty) $req:tt [optional] $unit:tt $range:tt
        $choices:tt [] $was:tt) => {
        #[doc = ::core::concat!("`", ::core::stringify!($port), "`, checked as declared; `None` when unset.")]
        #[allow(dead_code)]
        $vis fn $port<W: ?Sized>(
            &self,
            cx: &$crate::Ctx<'_, W>,
        ) -> ::core::result::Result<::core::option::Option<$ty>, $crate::Failure> {
            cx.try_get(<_ as ::core::convert::AsRef<$crate::Input<$ty>>>::as_ref(&self.$port))
        }
    };
    (@read ([$vis:vis] $dir:tt $port:ident $ty:ty) $req:tt [if_written] $unit:tt $range:tt
        $choices:tt [] $was:tt) => {
        #[doc = ::core::concat!("`", ::core::stringify!($port), "`, checked as declared; `None` when unset or its key is empty.")]
        #[allow(dead_code)]
        $vis fn $port<W: ?Sized>(
            &self,
            cx: &$crate::Ctx<'_, W>,
        ) -> ::core::result::Result<::core::option::Option<$ty>, $crate::Failure> {
            cx.try_get_written(<_ as ::core::convert::AsRef<$crate::Input<$ty>>>::as_ref(&self.$port))
        }
    };
    (@read ([$vis:vis] $dir:tt $port:ident $ty:ty) $req:tt [] $unit:tt $range:tt $choices:tt
        [$f:path => $out:ty] $was:tt) => {
        #[doc = ::core::concat!("`", ::core::stringify!($port), "`, checked as declared.")]
        #[allow(dead_code)]
        $vis fn $port<W: ?Sized>(
            &self,
            cx: &$crate::Ctx<'_, W>,
        ) -> ::core::result::Result<$out, $crate::Failure> {
            cx.read(<_ as ::core::convert::AsRef<$crate::Input<$ty>>>::as_ref(&self.$port), $f)
        }
    };
    (@read ([$vis:vis] $dir:tt $port:ident $ty:ty) $req:tt [optional] $unit:tt $range:tt
        $choices:tt [$f:path => $out:ty] $was:tt) => {
        #[doc = ::core::concat!("`", ::core::stringify!($port), "`, checked as declared; `None` when unset.")]
        #[allow(dead_code)]
        $vis fn $port<W: ?Sized>(
            &self,
            cx: &$crate::Ctx<'_, W>,
        ) -> ::core::result::Result<::core::option::Option<$out>, $crate::Failure> {
            cx.read_opt(<_ as ::core::convert::AsRef<$crate::Input<$ty>>>::as_ref(&self.$port), $f)
        }
    };
    (@read ([$vis:vis] $dir:tt $port:ident $ty:ty) $req:tt [if_written] $unit:tt $range:tt
        $choices:tt [$f:path => $out:ty] $was:tt) => {
        #[doc = ::core::concat!("`", ::core::stringify!($port), "`, checked as declared; `None` when unset or its key is empty.")]
        #[allow(dead_code)]
        $vis fn $port<W: ?Sized>(
            &self,
            cx: &$crate::Ctx<'_, W>,
        ) -> ::core::result::Result<::core::option::Option<$out>, $crate::Failure> {
            cx.read_written(<_ as ::core::convert::AsRef<$crate::Input<$ty>>>::as_ref(&self.$port), $f)
        }
    };
}
