# Hanging support for small objects, "objects with simple geometry" (Figure 2-8b, section 2.4).
kind: support
name: hang_small
label: hanging support for small objects
catalogue_order: 4
type: hanging
size_class: small
hold_height: 30
