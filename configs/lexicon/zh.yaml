# Simplified Chinese lexicon of sortcell's understanding (see docs/understanding.md).
# Chinese text is segmented by forward/backward maximum matching over these
# surfaces; numerals (一 两 十二 ...) are recognised without being listed.
# Values are the canonical English lemmas of en.yaml.
language: zh
version: 1

objects:
  fruit:
    apple: [苹果, 苹果儿]
    banana: [香蕉]
    strawberry: [草莓]
    lemon: [柠檬]
    lime: [青柠, 酸橙]
    peach: [桃子, 桃, 水蜜桃]
    pear: [梨, 梨子, 鸭梨]
    orange: [橙子, 橙, 橘子, 桔子, 柑橘, 橘]
    plum: [李子]
    carambola: [杨桃, 阳桃, 洋桃]
    grape: [葡萄]
    cherry: [樱桃, 车厘子]
    kiwi: [猕猴桃, 奇异果]
    mango: [芒果]
    apricot: [杏, 杏子]
    melon: [瓜, 甜瓜, 哈密瓜]
    pineapple: [菠萝, 凤梨]
    tomato: [西红柿, 番茄]
  item:
    block: [积木, 方块, 木块]
    cube: [立方体]
    ball: [球, 小球]
    cup: [杯子]
    mug: [马克杯]
    bottle: [瓶子]
    can: [罐子, 易拉罐]
    carton: [纸盒]

categories:
  fruit: [水果, 果子]
  item: [玩具]
  object: [东西, 物体, 物品, 物件, 所有东西]

containers:
  basket: [篮子, 篮, 筐, 筐子, 框, 框子, 菜篮, 果篮]
  box: [盒子, 盒, 箱子, 箱]
  bin: [桶, 垃圾桶, 桶子]
  tray: [托盘, 盘子, 盘]
  bowl: [碗]
  drawer: [抽屉]
  container: [容器]

colours:
  red: [红, 红色]
  green: [绿, 绿色, 青]
  yellow: [黄, 黄色]
  orange: [橙色, 橘色, 橘黄色]
  purple: [紫, 紫色]
  pink: [粉, 粉色, 粉红色]
  blue: [蓝, 蓝色]
  brown: [棕, 棕色, 褐色]
  white: [白, 白色]
  black: [黑, 黑色]
  gray: [灰, 灰色]

sizes:
  big: [大, 大个, 较大, 大一点]
  small: [小, 小个, 较小, 小一点]

locations:
  left: [左边, 左, 左侧, 左面, 左手边, 左方, 左手]
  right: [右边, 右, 右侧, 右面, 右手边, 右方, 右手]
  back: [后面, 后, 后边, 后侧, 后方, 背后]
  front: [前面, 前, 前边, 前侧, 前方]

locality_nouns: [边, 侧, 角, 角落, 位置, 那边, 这边, 一边]

surfaces: [桌子, 桌上, 桌面, 台子, 台面, 传送带, 生产线, 流水线, 地上]

quantities:
  all: [所有, 全部, 全, 每, 每个, 每一个, 各, 都, 统统, 通通, 全都, 一切, 所有的, 这些, 那些]
  one: [某个]
  definite: [这, 那, 这个, 那个]

# Numerals are parsed (一 二 两 三 ... 十 百); listed here are words beyond them.
numbers:
  2: [俩, 一对]
  3: [仨]

ordinals:
  "": [第]

classifiers: [个, 只, 颗, 粒, 枚, 串, 根, 块, 种, 堆, 条, 些]

verbs:
  place: [放, 放置, 摆, 摆放, 移, 移动, 挪, 搬, 搬运, 拿, 拿起, 抓, 抓取, 送, 装, 扔, 丢,
          分拣, 分类, 整理, 归类, 收拾, 捡, 拣, 推, 挑, 选出]
  other: [打开, 关上, 关闭, 旋转, 转, 举起, 抬起, 按, 切, 吃, 洗, 堆叠, 拉]
  forget: [忘记, 忘掉, 忘了, 删除, 删掉, 清除, 清空, 取消, 去掉]
  list: [列出, 显示, 说出, 告诉我, 念, 哪些, 什么]

rule_nouns: [规则, 规矩, 指令]

intents:
  stop: [停, 停止, 停下, 停下来, 暂停, 别动, 不要动, 停一下, 等一下, 终止, 急停, 停止分拣]
  status: [你看到了什么, 你看到什么, 看到了什么, 看到什么, 你看见了什么, 看见什么, 有什么,
           桌上有什么, 桌子上有什么, 现在有什么, 还有什么, 场景里有什么, 描述一下场景, 状态]
  forget: [全部忘掉, 重新开始]
  list: [有哪些规则, 规则有哪些, 有什么规则]

markers:
  destination: [到, 进, 入, 在, 至, 往, 向]
  source: [从]
  object: [把, 将]
  postposition: [里, 里面, 里头, 中, 内, 上, 上面, 当中]

conjunctions: [和, 跟, 与, 及, 以及, 还有, 然后, 再, 并且, 并]

pronouns:
  singular: [它]
  plural: [它们, 他们]

# A rule cannot exclude objects: a command holding one of these is not a rule.
negations: [不, 不要, 别, 不是, 不用, 除了, 以外, 之外]

# Self-corrections: what follows replaces the earlier phrase of its kind.
corrections: [不对, 我是说, 说错了, 应该是]

drop: [请, 请你, 麻烦, 麻烦你, 帮我, 帮忙, 帮, 给我, 你, 我, 小心, 小心地, 轻轻地, 轻轻, 慢慢地,
       慢慢, 快点, 赶快, 马上, 立刻, 现在, 一下, 一下子, 吧, 啊, 呀, 呢, 了, 的, 地, 得, 好, 好的,
       一些, 给, 要, 想, 需要, 可以, 能, 能不能, 可不可以, 机器人, 谢谢, 是, 面, 边上, 一块儿, 一起, 去吧,
       统一, 分别, 位于, 放好, 就, 也, 又, 还]
