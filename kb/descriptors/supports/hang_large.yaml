# Hanging support for large objects, "objects with complex geometry" (Figure 2-8a, section 2.4).
# Adjustable (section 4.10.2): the hung object's centre is set at hold_height.
kind: support
name: hang_large
label: hanging support for large objects
catalogue_order: 3
type: hanging
size_class: large
hold_height: 30
