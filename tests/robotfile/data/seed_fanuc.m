% FANUC-style arm, modified DH, from the seed tutorial (../shared/seeds/000), split into its statements.
clear ; clc; close all;
% 机器人各连杆参数值
d1 = 670; d2 = 0; d3 = 0; d4 = 1280; d5 = 0; d6 = 215;
a1 = 0; a2 = 312; a3 = 1075; a4 = 225; a5 = 0; a6 = 0;
alpha1 = 0 / 180 * pi; alpha2 = -90 / 180 * pi; alpha3 = 0 / 180 * pi;
alpha4 = -90 / 180 * pi; alpha5 = 90 / 180 * pi; alpha6 = -90 / 180 * pi;
% 建立连杆DH参数(修正的DH)
L(1)=Link([0 d1 a1 alpha1], 'modified'); L(1).qlim=[-pi,pi];
L(2)=Link([0 d2 a2 alpha2], 'modified'); L(2).qlim=[-pi,pi];L(2).offset = -pi/2;
L(3)=Link([0 d3 a3 alpha3], 'modified'); L(3).qlim=[-pi,pi];
L(4)=Link([0 d4 a4 alpha4], 'modified'); L(4).qlim=[-pi,pi];
L(5)=Link([0 d5 a5 alpha5], 'modified'); L(5).qlim=[-pi,pi];
L(6)=Link([0 d6 a6 alpha6], 'modified'); L(6).qlim=[-pi,pi];
% 定义机器人
FANUC=SerialLink(L(1:6),'name','FANUC');
FANUC.tool = transl(0,0,100);
FANUC.teach();
