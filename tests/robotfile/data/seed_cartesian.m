% 4-axis Cartesian robot from the seed tutorial (../shared/seeds/001): its code blocks in order.
which Link % 应返回Link.m的路径
ver('robotics') % 查看工具箱版本信息

% 四轴直角坐标机器人完整定义
L(1) = Link('theta', pi/2, 'a', 0, 'alpha', -pi/2, 'qlim', [0 500], 'modified'); % X轴
L(2) = Link('theta', pi/2, 'a', 0, 'alpha', pi/2, 'qlim', [0 400], 'modified'); % Y轴
L(3) = Link('theta', -pi/2, 'a', 0, 'alpha', -pi/2, 'qlim', [0 300], 'modified'); % Z轴
L(4) = Link('revolute', 'a', 300, 'qlim', [-100 100]*pi/180, 'modified'); % U轴
robot = SerialLink(L, 'name', '直角坐标机器人');
robot.base = transl(0, 0, 0); % 设置基坐标系

robot.teach('degrees'); % 'degrees'使角度显示为度而非弧度

% 工作空间计算与可视化
num_samples = 10000;
points = zeros(num_samples, 3);
for i = 1:num_samples
    q = [rand*500, rand*400, rand*300, (rand*2-1)*100*pi/180]; % 随机生成关节角
    T = robot.fkine(q); % 正向运动学求解
    points(i,:) = transl(T); % 提取位置坐标
end
plot3(points(:,1), points(:,2), points(:,3), 'b.', 'MarkerSize', 1);
hold on;
robot.plot([0 0 0 0]); % 显示机器人初始状态
grid on; axis equal;
xlabel('X(mm)'); ylabel('Y(mm)'); zlabel('Z(mm)');
title('直角坐标机器人工作空间');

q_start = [0, 0, 0, 0]; % 初始关节角 [X,Y,Z,U]
q_goal = [300, 200, 150, pi/4]; % 目标关节角
t = linspace(0, 5, 100); % 5秒内分100个时间点
[q, qd, qdd] = jtraj(q_start, q_goal, t); % 生成轨迹
robot.plot(q, 'trail', 'r'); % 显示运动过程,红色轨迹

% 定义起点和终点坐标
p_start = transl(300, 0, 150); % 齐次变换矩阵
p_goal = transl(300, 200, 150);
% 生成笛卡尔空间直线轨迹
T = ctraj(p_start, p_goal, length(t));
% 逆运动学求解
q_ik = robot.ikunc(T); % 使用数值逆解方法
robot.plot(q_ik, 'trail', 'b--'); % 蓝色虚线显示轨迹

set(gcf, 'Renderer', 'OpenGL') % 切换渲染引擎
opengl hardware % 启用硬件加速
q_ik = robot.ikunc(T, 'tol', 1e-3, 'alpha', 0.5);

% 启用快速渲染模式
robot.fast = true;
robot.plot(q);

% 导出URDF
robot.export('cartesian_robot.urdf', 'urdf');
% 添加末端工具
robot.tool = transl(0, 0, 50); % 50mm长的末端工具
