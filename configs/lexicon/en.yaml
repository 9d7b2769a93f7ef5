# English lexicon of sortcell's understanding (see docs/understanding.md).
# Surfaces are lower case and singular; plurals follow the English spelling
# rules unless listed under `plurals`. A surface may be several words
# ("star fruit"). Values are canonical English lemmas, shared with zh.yaml.
language: en
version: 1

# Things to sort, by category: canonical lemma -> surface words.
objects:
  fruit:
    apple: [apple]
    banana: [banana]
    strawberry: [strawberry]
    lemon: [lemon]
    lime: [lime]
    peach: [peach]
    pear: [pear]
    orange: [orange, mandarin, tangerine]
    plum: [plum]
    carambola: [carambola, star fruit, starfruit]
    grape: [grape]
    cherry: [cherry]
    kiwi: [kiwi, kiwifruit, kiwi fruit]
    mango: [mango]
    apricot: [apricot]
    melon: [melon]
    pineapple: [pineapple]
    tomato: [tomato]
  item:
    block: [block, brick]
    cube: [cube]
    ball: [ball]
    cup: [cup]
    mug: [mug]
    bottle: [bottle]
    can: [can, tin]
    carton: [carton]

# Words that name a whole category, or any object at all ("object").
categories:
  fruit: [fruit, fruit item, piece of fruit]
  item: [toy, item]
  object: [object, thing, stuff, everything, anything]

# Destinations: containers that stand in the cell's slots.
containers:
  basket: [basket, hamper]
  box: [box, crate, case]
  bin: [bin, bucket, trash can]
  tray: [tray, plate, dish]
  bowl: [bowl]
  drawer: [drawer]
  container: [container, receptacle]

colours:
  red: [red, reddish]
  green: [green, greenish]
  yellow: [yellow, yellowish]
  orange: [orange]
  purple: [purple, violet]
  pink: [pink]
  blue: [blue]
  brown: [brown]
  white: [white]
  black: [black]
  gray: [gray, grey]
  cyan: [cyan]

sizes:
  big: [big, large, huge, bigger, larger, biggest, largest]
  small: [small, little, tiny, smaller, smallest]

# Locations of the destination slots (the robot's left and right by default).
locations:
  left: [left, left hand, lefthand, left-hand, port, leftward, leftwards]
  right: [right, right hand, righthand, right-hand, starboard, rightward, rightwards]
  back: [back, rear, behind, far side, far end]
  front: [front, near side, near end]

# Nouns that carry nothing but a location ("the left side").
locality_nouns: [side, corner, end, part, edge, area, spot, half, hand side, slot]

# Where objects lie, and fixed parts of the cell: never sorted, never a destination
# ("the apples on the table", "the door").
surfaces: [table, board, desk, tabletop, table top, conveyor, belt, workspace, floor, ground,
           door, handle, lid, switch, button, lamp, light, lightbulb, light bulb, led, wall, shelf]

quantities:
  all: [all, every, each, both, all of, each of, every single, whole, rest of, remaining]
  one: [a, an, single]
  definite: [the, this, that]
  plural: [these, those]

numbers:
  0: [zero, none]
  1: [one]
  2: [two, couple of, a couple of, pair of, a pair of]
  3: [three]
  4: [four]
  5: [five]
  6: [six]
  7: [seven]
  8: [eight]
  9: [nine]
  10: [ten]
  11: [eleven]
  12: [twelve, dozen, a dozen]
  13: [thirteen]
  14: [fourteen]
  15: [fifteen]
  16: [sixteen]
  17: [seventeen]
  18: [eighteen]
  19: [nineteen]
  20: [twenty]
  30: [thirty]
  40: [forty]
  50: [fifty]

ordinals:
  1: [first]
  2: [second]
  3: [third]
  4: [fourth]
  5: [fifth]
  6: [sixth]
  7: [seventh]
  8: [eighth]
  9: [ninth]
  10: [tenth]
  "": [number, no, nr]

verbs:
  # Moving an object to a destination (or picking it for that).
  place: [put, place, move, sort, set, lay, drop, bring, take, carry, transfer, pack, store,
          throw, toss, deliver, load, deposit, stash, relocate, shift, push, slide, go,
          pick, pick up, grab, grasp, fetch, get, collect, gather, separate, classify,
          organise, organize, arrange, clean up, clear away, stow, fill, send, return, stack,
          stick, dump, chuck, plop, tuck, hand, get rid of]
  # Actions the cell does not perform: a command made only of these is unknown.
  other: [open, close, shut, rotate, turn, spin, lift, raise, press, switch, toggle, wipe,
          pour, cut, eat, wash, unstack, pull, flip, shake, hold, point, touch,
          sing, dance, play, make, solve, align]
  forget: [forget, delete, remove, clear, erase, reset, cancel, discard, drop all, wipe out]
  list: [list, show, tell, read, repeat, say, recite, which, what]

rule_nouns: [rule, instruction, sorting rule]

# Fixed phrases of intents besides sorting.
intents:
  stop: [stop, halt, abort, freeze, emergency stop, stop it, stop now, that is enough,
         pause, wait, hold on, stop sorting, cancel that]
  status: [what do you see, what can you see, what is on the table, what is there,
           what is in front of you, what do you have, what is left, status, describe the scene,
           describe the table, what lies on the table, what are you looking at,
           what is on the board, show me the scene, what do you see now]
  forget: [forget everything, forget all, start over, start again, reset everything]
  list: [what are the rules, what rules do you have, what have i told you]

markers:
  destination: [in, into, inside, on, onto, to, towards, toward, at, within, on top of,
                over to, in to, on to, next to, beside, near, close to, by]
  source: [from, off, out of, away from, of]
  object: []
  postposition: []

conjunctions: [and, then, and then, after that, also, as well as]

pronouns:
  singular: [it]
  plural: [them, they, those ones, these ones, ones]

# Relative clauses: "the apples that are red" gives the apples the colour; "the apple
# that is on the left" places the object, not the destination.
relatives: [that are, which are, that is, which is, who are, that were, which were]

# A rule names the objects to sort and cannot exclude some: a command holding one of
# these is not turned into a rule ("put the apples that are not red ...").
negations: [not, never, except, except for, but not, other than, apart from, aside from,
            excluding]

# Self-corrections: a phrase after one of these replaces the earlier phrase of its kind
# ("put the apples on the left, sorry, on the right").
corrections: [i mean, i meant, sorry, or rather, correction, make that]

# Removed by the syntax pre-processing: politeness, manner, time, fillers.
drop: [please, kindly, carefully, gently, softly, quickly, slowly, fast, now, right now,
       immediately, just, simply, could you, can you, would you, will you, could you please,
       can you please, would you please, i want you to, i would like you to, i need you to,
       you should, you need to, you must, we need to, let us, let's, lets, go ahead and,
       robot, hey, hi, hello, ok, okay, alright, all right, thanks, thank you, for me,
       also, too, again, there, here, some, any, please do, try to, make sure to,
       is, are, be, should, must, will, to be, way, all the way, up, down, with,
       lying, sitting, placed, located, over there,
       one by one, each one, yourself, um, uh, so]

plurals:
  fruit: fruits
  mandarin: mandarins
  kiwi fruit: kiwi fruits
  star fruit: star fruits
  piece of fruit: pieces of fruit
  fruit item: fruit items
  stuff: stuff
  everything: everything
  anything: anything
  case: cases
  dish: dishes
